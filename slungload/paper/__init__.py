"""The paper's study: model verification (2.2.4), the flight and anti-swing case studies
(section 3) and the reproduction that regenerates every figure with its numbers.

- :mod:`slungload.paper.verification`: Lagrange inverse dynamics flown on Newton-Euler;
- :mod:`slungload.paper.reproduce`: ``slungload reproduce`` (figures 3 to 20, summary.md);
- :mod:`slungload.paper.antiswing`: the anti-swing case studies (figures 13 to 20);
- :mod:`slungload.paper.study`: what a reproduction writes (files, table rows, paragraphs).
"""
