"""A shipped scenario archive in FMPy's SSP simulator, with cosim's answer.

FMPy 0.3.32's `fmpy.ssp.simulation.simulate_ssp` has two faults that matter for these files
(docs/interop.md, "FMPy"): it ignores the components' parameter sets, and it starts every connector
at 0.0 and steps without an initial exchange, so the tensioner's first step sees a rod force of 0
instead of the static 374 kN. This module passes the components' sets as the one set FMPy applies,
and adds the missing exchange to FMPy's own loop for the length of one call (nothing else of FMPy
changes). With both, FMPy gives `cosim run --scheme jacobi` bit for bit on every shipped archive
(tests/python/test_interop.py checks it).

    from riser_cosim.fmpy_ssp import simulate_ssp
    r = simulate_ssp("target/ssp/waves-2m.ssp")    # start, stop and step from the file
    r["time"], r["tensioner.piston.stroke"]        # one row per communication point after the start

Unlike FMPy's own result, whose row k holds the values after the step that *began* at its time,
each row here is labelled with the time at the *end* of its step, as cosim, libcosim and ecos
label it, and no row lies beyond the stop time (FMPy adds its clock up and may step once more).
"""
import zipfile
import xml.etree.ElementTree as ET
from contextlib import contextmanager

NS_SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
NS_OSP = "{http://opensimulationplatform.com/SSP/OSPAnnotations}"
NS_COSIM = "{urn:org.riser-cosim:master}"


def experiment(path):
    """(start, stop, step) of an archive: start and stop from its ssd:DefaultExperiment (FMPy's reader
    leaves it out), the step from cosim's master annotation, else the OSP one, else None."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ex = root.find(f"{NS_SSD}DefaultExperiment")
    if ex is None or ex.get("startTime") is None or ex.get("stopTime") is None:
        raise ValueError(f"{path}: no ssd:DefaultExperiment with startTime and stopTime; pass start_time and stop_time")
    step = None
    m = root.find(f".//{NS_COSIM}Master")
    if m is not None and m.get("step"):
        step = float(m.get("step"))
    else:
        o = root.find(f".//{NS_OSP}FixedStepAlgorithm")
        if o is not None:
            step = float(o.get("baseStepSize"))
    return float(ex.get("startTime")), float(ex.get("stopTime")), step


def component_parameter_set(path):
    """The components' parameter sets of the archive as the one system-level set FMPy's simulate_ssp
    applies (it ignores the components' own): names prefixed with the component, Booleans as 0.0/1.0
    (FMPy 0.3.32 sets a Boolean to `value != 0.0`, so the string 'false' would be set true)."""
    from fmpy.ssp.ssd import read_ssd, ParameterSet, Parameter
    ps = ParameterSet(name="components")
    for comp in read_ssd(str(path), validate=True).system.elements:
        for b in comp.parameterBindings:
            for s in b.parameterValues:
                for p in s.parameters:
                    value = p.value
                    if p.type == "Boolean":
                        value = 1.0 if value in ("true", "1") else 0.0
                    ps.parameters.append(Parameter(name=f"{comp.name}.{p.name}", type=p.type, value=value))
    return ps


@contextmanager
def initial_exchange():
    """FMPy's own loop with the one thing it leaves out: before the first step, every input connector
    takes the initialized output it is connected to (FMPy starts them all at 0.0)."""
    import fmpy.ssp.simulation as sim
    for name in ("do_step", "get_value"):
        if not callable(getattr(sim, name, None)):
            raise RuntimeError(f"fmpy.ssp.simulation has no {name}(): this FMPy ({_fmpy_version()}) is not the "
                               "one this workaround was written for (0.3.32)")
    do_step = sim.do_step
    pending = [True]

    def first_exchanged(component, time, step_size):
        if pending[0]:
            pending[0] = False
            system = component.parent
            comps = {c.name: c for c in system.elements}
            for conn in system.connections:
                value = sim.get_value(comps[conn.startElement], conn.startConnector)
                for c in comps[conn.endElement].connectors:
                    if c.name == conn.endConnector:
                        c.value = value
        return do_step(component, time, step_size)

    sim.do_step = first_exchanged
    try:
        yield
    finally:
        sim.do_step = do_step


def _fmpy_version():
    try:
        import fmpy
        return fmpy.__version__
    except ImportError:
        return "not installed"


def simulate_ssp(path, start_time=None, stop_time=None, step_size=None, exchange=True):
    """Runs the archive in FMPy's simulate_ssp with the components' parameter sets and (unless
    `exchange` is False, which gives FMPy's own start-up) the initial exchange. Start, stop and step
    default to the file's. Returns FMPy's structured array, each row labelled with the end of its step."""
    from fmpy.ssp.simulation import simulate_ssp as fmpy_simulate_ssp
    import numpy as np
    start, stop, step = experiment(path)
    start = start if start_time is None else start_time
    stop = stop if stop_time is None else stop_time
    step = step if step_size is None else step_size
    if step is None:
        raise ValueError(f"{path}: no step in the file (cosim or OSP annotation); pass step_size")
    ps = component_parameter_set(path)
    if exchange:
        with initial_exchange():
            r = fmpy_simulate_ssp(str(path), start_time=start, stop_time=stop, step_size=step, parameter_set=ps)
    else:
        r = fmpy_simulate_ssp(str(path), start_time=start, stop_time=stop, step_size=step, parameter_set=ps)
    # FMPy adds its clock up; the k-th row ends at start + (k + 1)·step, as the other tools count it
    end = start + (np.arange(len(r)) + 1) * step
    keep = end <= stop + 1e-9 * step
    r = r[keep].copy()
    r["time"] = end[keep]
    return r
