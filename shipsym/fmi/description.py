"""modelDescription.xml of a ship FMU, FMI 2.0 and FMI 3.0, from its variables (`variables.Layout`)."""
from __future__ import annotations

import datetime as _dt
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from ..version import __version__
from .variables import Layout, Variable, base_units


@dataclass(frozen=True)
class Header:
    """What the description says about the FMU as a whole."""

    model_name: str
    identifier: str  #: modelIdentifier: the shared library's name
    guid: str  #: FMI 2 guid, FMI 3 instantiationToken
    description: str
    start_time: float
    stop_time: float
    step_size: float  #: the default communication step
    internal_step: float  #: the RK4 step inside doStep
    model_exchange: bool
    co_simulation: bool


def _number(x: float) -> str:
    return repr(float(x))


def _units(layout: Layout) -> ET.Element:
    defs = ET.Element("UnitDefinitions")
    for unit in sorted({v.unit for v in layout.variables if v.unit}):
        factor, exponents = base_units(unit)
        u = ET.SubElement(defs, "Unit", name=unit)
        attrs = {k: str(e) for k, e in exponents}
        if factor != 1.0:
            attrs["factor"] = _number(factor)
        ET.SubElement(u, "BaseUnit", attrs)
    return defs


def _root(version: str, header: Header) -> ET.Element:
    attrs = {"fmiVersion": version, "modelName": header.model_name, "description": header.description,
             "generationTool": f"shipsym {__version__}",
             "generationDateAndTime": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
             "variableNamingConvention": "flat"}
    if version.startswith("2"):
        attrs.update(guid=header.guid, numberOfEventIndicators="0")
    else:
        attrs.update(instantiationToken=header.guid)
    return ET.Element("fmiModelDescription", attrs)


def _interfaces(root: ET.Element, version: str, header: Header) -> None:
    fmi3 = version.startswith("3")
    state = "FMUState" if fmi3 else "FMUstate"  # the standards spell it differently
    common = {"modelIdentifier": header.identifier, f"canGetAndSet{state}": "true",
              f"canSerialize{state}": "true", "providesDirectionalDerivative": "true"}
    if not fmi3:
        common["canNotUseMemoryManagementFunctions"] = "true"
    if header.model_exchange:
        me = dict(common)
        me.update({"needsCompletedIntegratorStep": "false"} if fmi3 else {"completedIntegratorStepNotNeeded": "true"})
        ET.SubElement(root, "ModelExchange", me)
    if header.co_simulation:
        cs = dict(common, canHandleVariableCommunicationStepSize="true", maxOutputDerivativeOrder="0")
        cs.update({"fixedInternalStepSize": _number(header.internal_step), "hasEventMode": "false"} if fmi3 else
                  {"canInterpolateInputs": "false"})
        ET.SubElement(root, "CoSimulation", cs)


def _text(root: ET.Element) -> str:
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _head(version: str, layout: Layout, header: Header) -> tuple[ET.Element, ET.Element]:
    """The root with the interfaces, units and default experiment, and its (empty) ModelVariables."""
    root = _root(version, header)
    _interfaces(root, version, header)
    root.append(_units(layout))
    ET.SubElement(root, "DefaultExperiment", startTime=_number(header.start_time),
                  stopTime=_number(header.stop_time), stepSize=_number(header.step_size))
    return root, ET.SubElement(root, "ModelVariables")


def _values(v: Variable, derivative_ref: int | None) -> dict[str, str]:
    """A variable's derivative reference (the state's index in FMI 2, its value reference in FMI 3), start
    value and unit."""
    out = {}
    if derivative_ref is not None:
        out["derivative"] = str(derivative_ref)
    if v.start is not None:
        out["start"] = _number(v.start)
    if v.unit:
        out["unit"] = v.unit
    return out


def fmi2_description(layout: Layout, header: Header) -> str:
    """The FMI 2.0 modelDescription.xml."""
    root, variables = _head("2.0", layout, header)
    for v in layout.variables:
        sv = ET.SubElement(variables, "ScalarVariable", _attributes(v))
        ET.SubElement(sv, "Real", _values(v, layout.index(v.derivative_of) if v.derivative_of else None))
    structure = ET.SubElement(root, "ModelStructure")
    _unknowns(structure, "Outputs", "Unknown", [layout.index(v.name) for v in layout.by_causality("output")])
    _unknowns(structure, "Derivatives", "Unknown",
              [layout.index(v.name) for v in layout.variables if v.derivative_of is not None])
    _unknowns(structure, "InitialUnknowns", "Unknown", [layout.index(v.name) for v in _initial_unknowns(layout)])
    return _text(root)


def _attributes(v: Variable) -> dict[str, str]:
    """What both versions say of a variable: name, value reference, description, causality, variability, initial."""
    attrs = {"name": v.name, "valueReference": str(v.value_reference), "description": v.description,
             "causality": v.causality, "variability": v.variability}
    if v.initial:
        attrs["initial"] = v.initial
    return attrs


def _initial_unknowns(layout: Layout) -> list[Variable]:
    return [v for v in layout.variables if v.initial == "calculated"]


def _unknowns(parent: ET.Element, group: str, tag: str, indices: list[int]) -> None:
    if not indices:
        return
    g = ET.SubElement(parent, group)
    for i in sorted(indices):
        ET.SubElement(g, tag, index=str(i))


def fmi3_description(layout: Layout, header: Header) -> str:
    """The FMI 3.0 modelDescription.xml."""
    root, variables = _head("3.0", layout, header)
    ET.SubElement(variables, "Float64", name="time", valueReference=str(TIME_REFERENCE), causality="independent",
                  variability="continuous", description="simulation time", unit="s")
    for v in layout.variables:
        ref = _reference(layout, v.derivative_of) if v.derivative_of else None
        ET.SubElement(variables, "Float64", {**_attributes(v), **_values(v, ref)})
    structure = ET.SubElement(root, "ModelStructure")
    for v in layout.by_causality("output"):
        ET.SubElement(structure, "Output", valueReference=str(v.value_reference))
    for v in layout.variables:
        if v.derivative_of is not None:
            ET.SubElement(structure, "ContinuousStateDerivative", valueReference=str(v.value_reference))
    for v in _initial_unknowns(layout):
        ET.SubElement(structure, "InitialUnknown", valueReference=str(v.value_reference))
    return _text(root)


#: FMI 3 declares the independent variable time: a value reference beyond every other
TIME_REFERENCE = 2**31 - 1


def _reference(layout: Layout, name: str) -> int:
    return layout.variables[layout.index(name) - 1].value_reference
