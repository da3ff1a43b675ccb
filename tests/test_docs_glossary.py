"""The glossary covers every heading and named term of the formula sheet, linked per chapter."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GLOSSARY = (ROOT / "docs" / "glossary.md").read_text(encoding="utf-8")
SHEET_CANDIDATES = [ROOT.parent / "shared" / "seed" / "roboterkinematik.md"]

# the sheet's headings and bold terms (as the sheet spells them) and its named terms
HEADINGS = [
    "Roboterkinematik", "Rotation eines kartesischen Koordinatensystems", "Eulerwinkel",
    "Drehwinkel und Drehvektor", "Quaternionen", "hamiltonsche Quaternionen", "Hamilton-Zahlen",
    "Rotation und Translation", "homogene Transformation", "Denavit-Hartenberg Parameter",
    "Vorwärtskinematik", "Rückwärtskinematik", "Parallelroboter", "Geschwindigkeiten",
    "Roboterdynamik", "Mehrkörpersystem", "Kalman-Filter", "Mobile Roboter",
    "Navigation", "Bug-Algorithmus", "Distanztransformation", "Probabilistic Roadmap Method",
    "Rapidly-Exploring Random Tree", "Algorithmus von Dijkstra",
]
TERMS = [
    "Verkettung von Rotationen", "elementare Rotationen", "Koordinatenwinkel", "Skalaranteil",
    "Vektoranteil", "Hamilton-Regeln", "Schiefkörper", "Verkettung von Transformationen",
    "Basis- und Werkzeug-Koordinatensystem", "Konfiguration", "kartesische Bewegung",
    "Werkzeuggeschwindigkeit", "Gelenkgeschwindigkeiten", "Jacobi-Matrix", "singuläre Lage",
    "Strecklage", "2 Drehachsen fluchten", "Handwurzelsingularität", "Beweglichkeit",
    "Bewegungsgleichung", "viskoser Reibungskoeffizient", "Coulombsche Reibung", "Gewicht",
    "inverse Dynamik", "direkte Dynamik", "Auslegung von Antrieben",
    "Regelung mit Kompensation der dynamischen Kräfte", "Massenmatrix", "Reibmomente",
    "Gewichtsmomente", "Kraftvektor am TCP", "Tool Centre Point", "kartesischen Koordinaten",
    "Tiefpass", "modellbasierte Filter", "Extended Kalman Filter", "Zustandsvektor",
    "Steuergröße", "Messungen", "Prozessrauschen", "Messrauschen", "Kovarianzmatrix",
    "Prädiktion", "Korrektur", "Kalman-Matrix", "Tuning", "Standardabweichung",
    "Lokalisierung", "reaktive Navigation", "Gitterkarte", "befahrbare Zellen", "Wegekarte",
    "Kreissegmente", "topologische Karte", "gewichteter Graph", "kürzester Weg",
]


@pytest.mark.parametrize("term", HEADINGS + TERMS)
def test_term_is_in_the_glossary(term: str) -> None:
    assert term.lower() in GLOSSARY.lower(), term


def test_every_sheet_heading_is_listed() -> None:
    # the sheet ships beside the repository in the course material; when it is there, its
    # headings must all be in HEADINGS (so a new heading cannot be forgotten)
    sheets = [p for p in SHEET_CANDIDATES if p.exists()]
    for sheet in sheets:
        for line in sheet.read_text(encoding="utf-8").splitlines():
            if line.startswith("#"):
                title = re.sub(r"\(.*\)", "", line.lstrip("#")).strip()
                assert title in HEADINGS, title
    assert len(HEADINGS) >= 18


@pytest.mark.parametrize("page", ["rotations", "transforms", "dh", "inverse_kinematics",
                                  "velocity_kinematics", "dynamics", "parallel", "kalman",
                                  "mobile"])
def test_chapter_pages_link_their_glossary_section(page: str) -> None:
    text = (ROOT / "docs" / f"{page}.md").read_text(encoding="utf-8")
    anchor = re.search(r"\(glossary\.md#([a-z-]+)\)", text)
    assert anchor, page
    headings = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-")
                for h in re.findall(r"^## (.+)$", GLOSSARY, re.M)}
    assert anchor.group(1) in headings
