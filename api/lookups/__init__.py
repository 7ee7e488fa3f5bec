"""Added-resistance lookup tables (issue 11): list, describe, query, download (scope lookups:read)."""
