"""Reporting: Figures 4-18, Tables 3-8, REPORT.md, one run's figure, and the comparison of result trees."""
