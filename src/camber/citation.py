"""The paper camber implements, cited once: McElwaine, Takagi & Huppert (2012).

J. N. McElwaine, D. Takagi & H. E. Huppert, Surface curvature of steady granular flows,
Granular Matter 14 (2012) 229–234, doi:10.1007/s10035-012-0339-y. Equation numbers in camber's
docstrings, outputs and documentation are those of this paper.
"""

from __future__ import annotations

__all__ = ["AUTHORS", "SHORT_AUTHORS", "YEAR", "TITLE", "JOURNAL", "VOLUME", "PAGES", "DOI",
           "PAPER", "SHORT"]

AUTHORS = "J. N. McElwaine, D. Takagi & H. E. Huppert"
SHORT_AUTHORS = "McElwaine, Takagi & Huppert"
YEAR = 2012
TITLE = "Surface curvature of steady granular flows"
JOURNAL = "Granular Matter"
VOLUME = 14
PAGES = "229–234"
DOI = "10.1007/s10035-012-0339-y"

#: The full citation in one line (as printed in the LaTeX document of ``camber verify --latex``).
PAPER = f"{AUTHORS} ({YEAR}), {TITLE}, {JOURNAL} {VOLUME}, {PAGES}, doi:{DOI}"
#: The short form of the file attributes: authors, year, journal, volume and DOI.
SHORT = f"{SHORT_AUTHORS} ({YEAR}), {JOURNAL} {VOLUME}, doi:{DOI}"
