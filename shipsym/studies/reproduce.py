"""`shipsym reproduce`: the paper's cases, figures and reports/paper_reproduction.md, section by section."""
from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

from ..io.files import atomic_write
from .captive import captive_section
from .paper_calm import calm_water_section
from .paper_setup import paper_setup_section
from .paper_waves import waves_section
from .sensitivity import sensitivity_section, waves_sensitivity_section
from .steady import steady_section
from .validation import validation_section
from .estimate_validation import estimate_section
from .rudder_uncertainty import rudder_uncertainty_section
from .turn_sensitivity import turn_sensitivity_section
from .uncertainty import uncertainty_section


def _sections(out: Path) -> list[tuple[str, Callable[[], list[str]]]]:
    sections = [
        ("§3.2–3.3 in calm water and the KVLCC2 manoeuvres", lambda: calm_water_section(out)),
        ("sensitivity of the calm-water drift", sensitivity_section),
        ("§3.3 as the authors' code most likely ran it", paper_setup_section),
        ("§3.3 in wind and waves", lambda: waves_section(out)),
        ("sensitivity of the wave case", waves_sensitivity_section),
        ("validation against the MMG standard method's manoeuvres", lambda: validation_section(out)),
        ("the KVLCC2 from main particulars only", lambda: estimate_section(out)),
        ("steady states, course stability and the sailing polar", lambda: steady_section(out)),
        ("virtual towing tank: captive tests and identification", lambda: captive_section(out)),
        ("which coefficients the manoeuvre indices depend on", lambda: turn_sensitivity_section(out)),
        ("uncertainty of the turning indices from noisy captive tests", lambda: uncertainty_section(out)),
        ("rudder area under coefficient uncertainty", lambda: rudder_uncertainty_section(out)),
    ]
    # sections of installed extension packages (`shipsym.report_sections` entry points: the OCP's), each
    # placed before the section it names
    from ..plugins import plugin_entry_points

    for provide in plugin_entry_points("shipsym.report_sections"):
        for title, before, section in provide():
            at = next((k for k, (name, _) in enumerate(sections) if name == before), len(sections))
            sections.insert(at, (title, lambda section=section: section(out)))
    return sections


def reproduce(out: str | Path = "reports", log=sys.stderr) -> Path:
    """Run the cases, write the figures and paper_reproduction.md into `out`; returns the report's path."""
    out = Path(out).resolve()  # sections hand files in it to scenario files, which resolve relative to themselves
    lines: list[str] = []
    sections = _sections(out)
    for k, (title, section) in enumerate(sections, start=1):
        tic = time.perf_counter()
        print(f"[{k}/{len(sections)}] {title} …", file=log, flush=True)
        lines += section()
        print(f"[{k}/{len(sections)}] {title}: {time.perf_counter() - tic:.0f} s", file=log, flush=True)
    lines += ["", "Figures: " + ", ".join(sorted(p.name for p in out.glob("*.png"))), ""]
    report = out / "paper_reproduction.md"
    atomic_write(report, lambda tmp: Path(tmp).write_text("\n".join(lines)))
    return report
