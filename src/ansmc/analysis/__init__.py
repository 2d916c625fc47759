"""Analysis of simulation runs: metrics, figures, reports."""
