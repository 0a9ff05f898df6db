"""Write the kinematic-kinetic variants of the scenario system files into examples/study/.

    python3 tools/study/make_kk.py            (run from the repository root)

The kinetic-kinematic files in examples/ (force into the tensioner, velocity out of it, docs/model.md §4)
are the source; the variant swaps the exchange direction (docs/model.md §1):

    tensioner coupling.mode = 1: input rod.velocity, output rod.force_out
    riser     coupling.mode = 1: input winch.force,  output winch.velocity
    riser.winch.velocity -> tensioner.rod.velocity,  tensioner.rod.force_out -> riser.winch.force

platform.accel_z and disconnected -> arv.trigger stay; rod.accel, payout and payout_rate are not used in
this direction. The power bond is redefined on the new pair, the consistency check and the parameter link
(static tension, <cosim:ParameterLink> with its value in the riser's parameter set) stay; the check compares riser.winch.force (the exchanged force) instead of
riser.winch.tension, which reads 0 in coupling.mode 1.
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ["calm-disconnect", "waves-2m"]


def convert(text: str, name: str) -> str:
    out = text
    out = re.sub(r'name="%s"' % re.escape(name), 'name="%s-kk"' % name, out, count=1)
    out = out.replace('source="../target/', 'source="../../target/')
    out = out.replace('source="plots/', 'source="../plots/')
    # riser connectors
    out = out.replace(
        '<ssd:Connector name="winch.payout_rate" kind="input"><ssc:Real unit="m/s"/></ssd:Connector>',
        '<ssd:Connector name="winch.force" kind="input"><ssc:Real unit="N"/></ssd:Connector>\n'
        '          <ssd:Connector name="winch.velocity" kind="output"><ssc:Real unit="m/s"/></ssd:Connector>')
    out = re.sub(r'\s*<ssd:Connector name="winch.payout" kind="input">.*?</ssd:Connector>', '', out)
    out = re.sub(r'\s*<ssd:Connector name="winch.tension" kind="output">.*?</ssd:Connector>', '', out)
    out = re.sub(r'\s*<ssd:Connector name="winch.accel" kind="output">.*?</ssd:Connector>', '', out)
    # tensioner connectors
    out = out.replace(
        '<ssd:Connector name="rod.force" kind="input"><ssc:Real unit="N"/></ssd:Connector>',
        '<ssd:Connector name="rod.velocity" kind="input"><ssc:Real unit="m/s"/></ssd:Connector>\n'
        '          <ssd:Connector name="rod.force_out" kind="output"><ssc:Real unit="N"/></ssd:Connector>')
    out = re.sub(r'\s*<ssd:Connector name="rod.accel" kind="input">.*?</ssd:Connector>', '', out)
    out = re.sub(r'\s*<ssd:Connector name="piston.velocity" kind="output">.*?</ssd:Connector>', '', out)
    out = re.sub(r'\s*<ssd:Connector name="piston.payout" kind="output">.*?</ssd:Connector>', '', out)
    # coupling.mode parameters
    riser_p = '<ssv:Parameter name="coupling.mode"><ssv:Integer value="1"/></ssv:Parameter>'
    n = 0

    def add_mode(m):
        nonlocal n
        n += 1
        return m.group(0) + "\n                  " + riser_p

    out = re.sub(r'<ssv:Parameters>', add_mode, out)
    if n != 2:
        raise SystemExit(f"{name}: expected two parameter sets, found {n}")
    # connections
    conns = re.search(r'<ssd:Connections>.*?</ssd:Connections>', out, re.S)
    keep = [c for c in re.findall(r'<ssd:Connection [^>]*/>', conns.group(0))
            if 'platform.accel_z' in c or 'arv.trigger' in c]
    new = ['<ssd:Connection startElement="riser" startConnector="winch.velocity" endElement="tensioner" endConnector="rod.velocity"/>',
           '<ssd:Connection startElement="tensioner" startConnector="rod.force_out" endElement="riser" endConnector="winch.force"/>']
    body = "<ssd:Connections>\n      <!-- kinematic-kinetic exchange (velocity into the tensioner, force out of it) -->\n      " + \
        "\n      ".join(new + keep) + "\n    </ssd:Connections>"
    out = out[:conns.start()] + body + out[conns.end():]
    out = re.sub(r'<cosim:PowerBond [^>]*/>',
                 '<cosim:PowerBond name="rod" forceOutput="tensioner.rod.force_out" forceInput="riser.winch.force"\n'
                 '              velocityOutput="riser.winch.velocity" velocityInput="tensioner.rod.velocity"/>', out, flags=re.S)
    # the inputs left open are those of the other (kinetic-kinematic) direction
    out = re.sub(r'\s*<cosim:OpenInput variable="(riser\.winch\.force|tensioner\.rod\.velocity)"[^>]*/>', '', out)
    out = out.replace(
        '<cosim:OpenInput variable="riser.disconnect"',
        '<cosim:OpenInput variable="riser.winch.payout_rate" reason="kinetic-kinematic exchange only (coupling.mode = 0)"/>\n'
        '          <cosim:OpenInput variable="tensioner.rod.force" reason="kinetic-kinematic exchange only (coupling.mode = 0)"/>\n'
        '          <cosim:OpenInput variable="riser.winch.payout" reason="kinetic-kinematic exchange only (coupling.mode = 0)"/>\n'
        '          <cosim:OpenInput variable="tensioner.rod.accel" reason="kinetic-kinematic exchange only (coupling.mode = 0)"/>\n'
        '          <cosim:OpenInput variable="riser.disconnect"', 1)
    # riser.winch.tension reads 0 in coupling.mode 1; the exchanged static force is riser.winch.force
    out = out.replace('<cosim:ConsistencyCheck a="riser.winch.tension"', '<cosim:ConsistencyCheck a="riser.winch.force"')
    out = re.sub(r'<!-- Scenario .*?-->',
                 f'<!-- Scenario \'{name}\' in the kinematic-kinetic exchange direction (coupling study, docs/coupling-study.md).\n'
                 f'     Generated from examples/{name}.ssd by tools/study/make_kk.py; do not edit by hand. -->', out, count=1, flags=re.S)
    return out


def main():
    for name in SCENARIOS:
        src = (ROOT / "examples" / f"{name}.ssd").read_text()
        dst = ROOT / "examples" / "study" / f"{name}-kk.ssd"
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_text(convert(src, name))
        print(dst)


if __name__ == "__main__":
    sys.exit(main())
