"""`make report`: the studies whirl exists for, regenerated as docs/report.md.

One module per section (s1_nonlinearity ... s7_claims) and common (the cache of
whirl's outputs, running whirl in parallel, TSV, the markdown with each number's
command beside it, the figure style shared with scripts/figures/)."""
