#!/usr/bin/env python3
"""compose_stack_sync.py COMPOSE.yaml STACK.yaml

Checks that a stack file for `adaptarm launch` mirrors a compose file (read as docker-compose
resolves it with no variable set: YAML anchors and merge keys, `${VAR:-default}` -> default;
no docker-compose needed): the same process names, each `adaptarm` command line exactly as launch
builds it (verb, then the stack's defaults as --key value in key order, then the process args),
the same environment (stack-wide merged with per-process), ends_run <-> the label
adaptarm.ends_run, and a start order that respects depends_on. Prints every difference; exit 1 if any.
"""
import re
import sys

import yaml

VARIABLE = re.compile(r"\$\{(\w+)(?::?-([^}]*))?\}")


def with_defaults(value):
    """Compose interpolation with an empty environment: ${VAR:-default} and ${VAR-default} give
    the default, ${VAR} the empty string; $$ is a literal $."""
    if isinstance(value, str):
        return VARIABLE.sub(lambda m: m.group(2) or "", value).replace("$$", "$")
    if isinstance(value, list):
        return [with_defaults(v) for v in value]
    if isinstance(value, dict):
        return {k: with_defaults(v) for k, v in value.items()}
    return value


ROLES = ["plant", "controller", "supervisor", "recorder"]  # nodes::Roster::to_string order


def launch_roster(stack):
    """The ADAPTARM_ROSTER launch gives every process: the roles of the stack's processes."""
    verbs = ["recorder" if p["verb"] == "record" else p["verb"] for p in stack["processes"]]
    return ",".join(role for role in ROLES for verb in verbs if verb == role)


def expected_command(stack, process):
    defaults = stack.get("defaults") or {}
    argv = [process["verb"]]
    for key in sorted(defaults):  # std::map order, as cmd_launch.cpp passes them
        argv += ["--" + key, str(defaults[key])]
    return argv + [str(a) for a in process.get("args") or []]


def main(compose_path, stack_path):
    with open(compose_path) as f:
        services = with_defaults(yaml.safe_load(f)["services"])
    # Services behind a profile (the live-view bridge) are optional: `up` alone does not start them.
    services = {name: s for name, s in services.items() if not s.get("profiles")}
    with open(stack_path) as f:
        stack = yaml.safe_load(f)
    problems = []
    for key in ("run", "vendor-config"):
        if key in (stack.get("defaults") or {}):
            problems.append(f"stack defaults.{key}: launch makes it an absolute path; put it in each process's args")
    processes = stack["processes"]
    names = [p["name"] for p in processes]
    if sorted(names) != sorted(services):
        problems.append(f"processes {sorted(names)} != compose services {sorted(services)}")
    for index, process in enumerate(processes):
        name = process["name"]
        service = services.get(name)
        if service is None:
            continue
        command = [str(a) for a in service.get("command") or []]
        if command != expected_command(stack, process):
            problems.append(f"{name}: compose command {command}\n    != stack argv {expected_command(stack, process)}")
        env = {k: str(v) for k, v in (stack.get("environment") or {}).items()}
        env.update({k: str(v) for k, v in (process.get("env") or {}).items()})
        env.setdefault("ADAPTARM_ROSTER", launch_roster(stack))
        service_env = {k: str(v) for k, v in (service.get("environment") or {}).items()}
        if service_env != env:
            problems.append(f"{name}: compose environment {service_env}\n    != stack environment {env}")
        ends_run = str((service.get("labels") or {}).get("adaptarm.ends_run", "false")).lower() == "true"
        if ends_run != bool(process.get("ends_run", False)):
            problems.append(f"{name}: ends_run {process.get('ends_run', False)} but compose label adaptarm.ends_run={ends_run}")
        for dependency in service.get("depends_on") or {}:
            if dependency not in names[:index]:
                problems.append(f"{name}: depends on {dependency}, which the stack does not start before it")
    for p in problems:
        print("MISMATCH " + p)
    if problems:
        return 1
    print(f"compose services and {stack_path} agree on {len(processes)} processes")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
