#!/usr/bin/env python3
"""The text files of the deployment kit (deploy/, docs/deployment.md) say what the docs promise.

fleet.xml: well-formed, a Cyclone configuration whose discovery announces every second
(SPDPInterval: agents wait for the whole team, docs/agent.md) for the domain the example agent
files use, on a named interface. dfagent@.service: the keys the agent relies on (Type=notify and
a watchdog: the agent pings from its loop; the limits that let it lock memory and take
SCHED_FIFO). 80-can0.network: a bus-off restart delay. Usage: check_deploy_kit.py DEPLOY_DIR
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

NS = "{https://cdds.io/config}"
problems = []


def check(condition, message):
    if not condition:
        problems.append(message)


def robot_domains(deploy):
    domains = set()
    for toml in sorted((deploy / "robots").glob("*.toml")):
        found = re.search(r"^\s*domain_id\s*=\s*(\d+)", toml.read_text(), re.MULTILINE)
        check(found is not None, f"{toml}: no [dds] domain_id")
        if found:
            domains.add(found.group(1))
    return domains


def check_fleet_xml(deploy):
    path = deploy / "cyclonedds" / "fleet.xml"
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        check(False, f"{path}: not well-formed XML: {e}")
        return
    check(root.tag == NS + "CycloneDDS", f"{path}: the root is {root.tag}, not CycloneDDS")
    domains = root.findall(NS + "Domain")
    check(len(domains) == 1, f"{path}: {len(domains)} <Domain> elements, expected one")
    if not domains:
        return
    domain = domains[0]
    wanted = robot_domains(deploy)
    check(wanted == {domain.get("Id")},
          f"{path}: Domain Id={domain.get('Id')!r}, the robot files use domain_id {sorted(wanted)}")
    spdp = domain.find(f"{NS}Discovery/{NS}SPDPInterval")
    check(spdp is not None and spdp.text.strip() == "1 s", f"{path}: Discovery/SPDPInterval is not 1 s")
    interface = domain.find(f"{NS}General/{NS}Interfaces/{NS}NetworkInterface")
    check(interface is not None and interface.get("name"), f"{path}: no NetworkInterface name=...")
    size = domain.find(f"{NS}General/{NS}MaxMessageSize")
    check(size is not None, f"{path}: no General/MaxMessageSize")


def unit_keys(path):
    keys = {}
    for line in path.read_text().splitlines():
        line = line.strip()
        if line and not line.startswith(("#", ";", "[")) and "=" in line:
            key, value = line.split("=", 1)
            keys.setdefault(key.strip(), []).append(value.strip())
    return keys


def check_unit(deploy):
    path = deploy / "systemd" / "dfagent@.service"
    keys = unit_keys(path)
    for key, value in [("Type", "notify"), ("Restart", "on-failure"), ("WatchdogSec", "2"),
                       ("LimitMEMLOCK", "infinity"), ("LimitRTPRIO", "99")]:
        check(value in keys.get(key, []), f"{path}: {key}={value} missing (has {keys.get(key)})")
    check(any("/etc/dfcov/%i.toml" in v for v in keys.get("ExecStart", [])),
          f"{path}: ExecStart does not read /etc/dfcov/%i.toml")
    check(any("CYCLONEDDS_URI=file:///etc/dfcov/cyclonedds.xml" in v for v in keys.get("Environment", [])),
          f"{path}: no Environment=CYCLONEDDS_URI=file:///etc/dfcov/cyclonedds.xml")
    check(any("time-sync.target" in v for v in keys.get("After", [])), f"{path}: not After=time-sync.target")


def check_network(deploy):
    path = deploy / "can" / "80-can0.network"
    keys = unit_keys(path)
    check(keys.get("Name") == ["can0"], f"{path}: [Match] Name=can0 missing")
    check("RestartSec" in keys, f"{path}: no RestartSec (bus-off would never recover)")
    script = (deploy / "can" / "setup-can.sh").read_text()
    check("restart-ms" in script, "setup-can.sh does not set restart-ms")


def main():
    deploy = pathlib.Path(sys.argv[1])
    check_fleet_xml(deploy)
    check_unit(deploy)
    check_network(deploy)
    for p in problems:
        print("FAIL:", p)
    print(f"{len(problems)} problem(s) in {deploy}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
