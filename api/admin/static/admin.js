// seakeep admin dashboard: polls the dashboard's JSON and updates the DOM in place.
// Every value from the server goes in through textContent (never innerHTML): a hull named
// <script>alert(1)</script> is shown as text.
"use strict";

// ?poll=<ms> on a page's URL polls faster or slower (200 ms .. 60 s; tests watch a job closely)
const POLL_MS = Math.min(60000, Math.max(200,
  Number(new URLSearchParams(location.search).get("poll")) || Number(document.body.dataset.pollMs) || 2000));

function el(tag, text, cls) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = String(text);
  if (cls) node.className = cls;
  return node;
}

function seconds(v) {
  return v === null || v === undefined ? "-" : v.toFixed(1) + " s";
}

function setBar(bar, progress) {
  const p = Math.max(0, Math.min(1, Number(progress) || 0));
  bar.setAttribute("aria-valuenow", String(p));
  bar.setAttribute("role", "progressbar");
  bar.querySelector("span").style.width = (100 * p).toFixed(1) + "%";
}

function progressCell(job) {
  const td = el("td");
  const bar = el("div", null, "bar");
  bar.appendChild(el("span"));
  setBar(bar, job.progress);
  td.appendChild(bar);
  td.appendChild(el("div", job.progress_message, "hint message"));
  return td;
}

function jobRow(job) {
  const tr = el("tr");
  tr.dataset.jobId = job.id;
  tr.dataset.status = job.status;
  const link = el("a", job.id.slice(0, 8));
  link.href = "/admin/jobs/" + encodeURIComponent(job.id);
  const first = el("td");
  first.appendChild(link);
  tr.appendChild(first);
  tr.appendChild(el("td", job.status, "status status-" + job.status));
  tr.appendChild(el("td", job.kind));
  tr.appendChild(el("td", job.owner));
  tr.appendChild(el("td", job.hull_name, "hull"));
  tr.appendChild(progressCell(job));
  tr.appendChild(el("td", seconds(job.wait_s), "num"));
  tr.appendChild(el("td", seconds(job.elapsed_s), "num"));
  tr.appendChild(el("td", job.attempts + "/" + job.max_attempts, "num"));
  tr.appendChild(el("td", job.worker || "-"));
  tr.appendChild(el("td", job.error_summary, "error-summary"));
  return tr;
}

function jobList(table) {
  const form = document.getElementById("filters");
  const next = document.getElementById("next-page");
  const first = document.getElementById("first-page");
  const state = document.getElementById("poll-state");
  const params = new URLSearchParams(location.search);
  for (const name of ["status", "kind", "owner"]) {
    if (params.get(name)) form.elements[name].value = params.get(name);
  }
  let cursor = null;
  let nextCursor = null;
  let polls = 0;

  async function poll() {
    const query = new URLSearchParams();
    for (const name of ["status", "kind", "owner"]) {
      if (form.elements[name].value) query.set(name, form.elements[name].value);
    }
    if (cursor) query.set("cursor", cursor);
    try {
      const answer = await fetch(table.dataset.source + "?" + query, {credentials: "same-origin",
                                                                      headers: {Accept: "application/json"}});
      if (answer.status === 401) { location.href = "/admin/login?next=" + encodeURIComponent(location.pathname); return; }
      const body = await answer.json();
      if (!answer.ok) { state.textContent = body.detail || ("error " + answer.status); return; }
      const tbody = table.tBodies[0];
      tbody.replaceChildren(...body.items.map(jobRow));
      if (!body.items.length) tbody.appendChild(el("tr")).appendChild(el("td", "no jobs")).colSpan = 11;
      nextCursor = body.next_cursor;
      next.disabled = !nextCursor;
      polls += 1;
      table.dataset.polls = String(polls);
      state.textContent = "updated " + new Date().toLocaleTimeString();
    } catch (err) {
      state.textContent = "cannot reach the server; retrying";
    }
  }

  form.addEventListener("submit", (event) => {
    event.preventDefault();
    cursor = null;
    const shown = new URLSearchParams();
    for (const name of ["status", "kind", "owner"]) {
      if (form.elements[name].value) shown.set(name, form.elements[name].value);
    }
    history.replaceState(null, "", location.pathname + (shown.toString() ? "?" + shown : ""));
    poll();
  });
  next.addEventListener("click", () => { if (nextCursor) { cursor = nextCursor; poll(); } });
  first.addEventListener("click", () => { cursor = null; poll(); });
  poll();
  setInterval(poll, POLL_MS);
}

function jobPage(section) {
  const bar = document.getElementById("job-progress");
  setBar(bar, bar.getAttribute("aria-valuenow"));
  if (!["queued", "running"].includes(section.dataset.status)) return;
  const timer = setInterval(async () => {
    try {
      const answer = await fetch(section.dataset.source, {credentials: "same-origin", headers: {Accept: "application/json"}});
      if (!answer.ok) return;
      const job = await answer.json();
      document.getElementById("job-status").textContent = job.status;
      document.getElementById("job-status").className = "status-" + job.status;
      document.getElementById("job-message").textContent = job.progress_message;
      document.getElementById("attempts").textContent = job.attempts + " of " + job.max_attempts;
      setBar(bar, job.progress);
      if (!["queued", "running"].includes(job.status)) {
        clearInterval(timer);
        location.reload();  // the finished job's page: results, plots, error, buttons
      }
    } catch (err) { /* the next poll tries again */ }
  }, POLL_MS);
}

document.addEventListener("DOMContentLoaded", () => {
  const table = document.getElementById("job-list");
  if (table) jobList(table);
  const section = document.getElementById("job");
  if (section) jobPage(section);
});
