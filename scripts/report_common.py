"""What the benchmark reports (growth_report.py, latency_report.py) share: the command line
(JSON_FILE --md OUT.md --png OUT.png [--command "..."]), the machine line, writing the markdown
and a headless matplotlib (Debian's python3-matplotlib, Agg backend).
"""
import argparse
import json
import os
import platform
import subprocess


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def parse_args():
    """JSON_FILE --md OUT.md --png OUT.png [--command "..."]."""
    ap = argparse.ArgumentParser()
    ap.add_argument("json_file")
    ap.add_argument("--md", required=True)
    ap.add_argument("--png", required=True)
    ap.add_argument("--command", default="")
    ap.add_argument("--flags", default="", help="the build's CMAKE_CXX_FLAGS_RELEASE, for the machine line")
    return ap.parse_args()


def compiler():
    """The first line of `c++ --version` (the compiler CMake picks by default), or "unknown"."""
    try:
        out = subprocess.run(["c++", "--version"], capture_output=True, text=True, check=False).stdout
        return out.splitlines()[0].strip() if out else "unknown"
    except OSError:
        return "unknown"


def load_json(path):
    with open(path) as f:
        return json.load(f)


def write_markdown(args, lines):
    """Writes lines to args.md, then the machine the run ended on and the command that made it."""
    flags = f", flags {args.flags}" if args.flags else ""
    lines = lines + [f"Machine: {cpu_model()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; "
                     f"compiler {compiler()}{flags}; load average "
                     f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} at the end of the run."]
    if args.command:
        lines += ["", f"Command: `{args.command}`"]
    with open(args.md, "w") as f:
        f.write("\n".join(lines) + "\n")


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display); imported only when a plot is drawn."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
