"""Results people can look at: figures (matplotlib, no display needed).

- :mod:`slungload.report.figures`: the figure style and the paper's figures of flights;
- :mod:`slungload.report.shaper_figures`: shapers' sensitivity curves.
"""
