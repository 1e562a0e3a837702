#!/usr/bin/env python3
"""Hostile inputs against `pkm`, classified (issue #18, docs/robustness.md).

Each case runs one `pkm` command on a malformed, extreme or hostile input
and is classified by what happened:

  clear error   exit 1 or 2 with a message on stderr that names what is wrong
                (the case's `expect` pattern), printable, at most 4 KB
  crash         killed by a signal (segfault, abort) or an exit code >= 128
  hang          no exit within the case's time limit
  silent-wrong  exit 0 where the input is wrong, or an error that does not say
                what is wrong (the pattern is missing), or non-printable bytes
                echoed, or an earlier output file lost

Every case is an input that must be refused; a case that passes silently is
a defect. Prints a table of input classes × outcomes (Markdown with --table)
and exits 1 when any case is not a clear error (--check).

  scripts/hostile-inputs.py --pkm build-ci/apps/pkm [--table FILE] [--check]
"""

import argparse
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
ROBOT = REPO / "config/robots/huang2025.yaml"
URDF = REPO / "config/robots/huang2025.urdf"


def robot_text():
    return ROBOT.read_text()


def urdf_text():
    return URDF.read_text()


class Sweep:
    def __init__(self, pkm, work):
        self.pkm = pkm
        self.work = Path(work)
        self.cases = []  # (klass, name, outcome, detail)

    def file(self, name, text, mode="w"):
        path = self.work / name
        if mode == "wb":
            path.write_bytes(text)
        else:
            path.write_text(text)
        return str(path)

    def robot_with(self, name, old, new):
        text = robot_text()
        assert old in text, old
        return self.file(name, text.replace(old, new, 1))

    def urdf_robot(self, name, old, new):
        text = urdf_text()
        assert old in text, old
        urdf = self.file(name + ".urdf", text.replace(old, new, 1))
        return self.file(name + ".yaml", "mechanism: prs3\nurdf: %s\nrotation_chart: zyx\n"
                         "limits: {slider_min: -0.2, slider_max: 1.0, rod_angle_max_deg: 60, force_max: 328}\n"
                         "actuator: {screw_lead: 0.005, efficiency: 0.9, rated_torque: 0.29, "
                         "encoder_counts_per_rev: 131072}\n" % urdf)

    def case(self, klass, name, args, expect, timeout=60, stdin=None, keep=None, exit_codes=(1, 2)):
        """Runs pkm ARGS; `expect` is a regex the error must match; `keep`: a
        file that must be unchanged afterwards (an earlier output)."""
        before = Path(keep).read_bytes() if keep else None
        start = time.monotonic()
        try:
            p = subprocess.run([self.pkm] + args, cwd=self.work, input=stdin, capture_output=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            self.cases.append((klass, name, "hang", "no exit in %d s" % timeout))
            return
        elapsed = time.monotonic() - start
        err = p.stderr
        rc = p.returncode
        if rc < 0 or rc >= 128:
            outcome, detail = "crash", "exit %d" % rc
        elif rc == 0 or rc not in exit_codes:
            outcome, detail = "silent-wrong", "exit %d" % rc
        elif not re.search(expect.encode(), err):
            outcome, detail = "silent-wrong", "message lacks /%s/: %r" % (expect, err[:200])
        elif re.search(rb"[\x00-\x08\x0b-\x1f\x7f]", err):
            outcome, detail = "silent-wrong", "control bytes echoed: %r" % err[:200]
        elif len(err) > 4096:
            outcome, detail = "silent-wrong", "%d bytes of messages" % len(err)
        elif keep and Path(keep).read_bytes() != before:
            outcome, detail = "silent-wrong", "earlier output changed"
        else:
            first = err.decode("utf-8", "replace").strip().splitlines()
            said = first[-1].replace(str(self.work) + "/", "").replace(str(self.work), ".") if first else ""
            outcome, detail = "clear error", "exit %d in %.2f s: %s" % (rc, elapsed, said[:160])
        self.cases.append((klass, name, outcome, detail))


def build_cases(s):
    r = str(ROBOT)
    # --- robot YAML ---------------------------------------------------------
    k = "robot file (YAML)"
    s.case(k, "mass not a number", ["ik", "--robot", s.robot_with("r1.yaml", "mass: 4.150", "mass: heavy"),
                                    "--in", "-"], r"platform.mass", stdin=b"z,alpha,beta\n0,0,0\n")
    s.case(k, "negative mass", ["urdf", "--robot", s.robot_with("r2.yaml", "mass: 0.646", "mass: -1")],
           r"slider.mass.*≥ 0")
    s.case(k, "inertia 1e-300", ["urdf", "--robot", s.robot_with(
        "r3.yaml", "inertia: [0.0324, 0.0324, 0.0645, 0, 0, 0]", "inertia: [1e-300, 0.0324, 0.0324, 0, 0, 0]")],
        r"singular.*1e-300")
    s.case(k, "duplicate key", ["urdf", "--robot", s.file("r4.yaml", robot_text() + "rod_length: 0.4\n")],
           r"duplicate")
    s.case(k, "unknown key", ["urdf", "--robot", s.file("r5.yaml", robot_text() + "rod_lenght: 0.4\n")],
           r"rod_lenght")
    s.case(k, "counts/rev 2^27 (0x6064 overflow)", ["urdf", "--robot", s.robot_with(
        "r6.yaml", "encoder_counts_per_rev: 131072", "encoder_counts_per_rev: 134217728")], r"0x6064")
    s.case(k, "counts/rev 1.5", ["urdf", "--robot", s.robot_with(
        "r7.yaml", "encoder_counts_per_rev: 131072", "encoder_counts_per_rev: 1.5")], r"whole number")
    s.case(k, "speed limit 0", ["urdf", "--robot", s.robot_with(
        "r8.yaml", "force_max: 328", "force_max: 328\n  slider_speed_max: 0")], r"slider_speed_max")
    s.case(k, "YAML syntax", ["urdf", "--robot", s.file("r9.yaml", "mechanism: [prs3\n")], r"YAML syntax")
    s.case(k, "deep YAML nesting", ["urdf", "--robot", s.file("r10.yaml", "a: " + "[" * 20000 + "]" * 20000 + "\n")],
           r"r10.yaml")
    s.case(k, "control bytes in a key", ["urdf", "--robot", s.file("r11.yaml", robot_text() + "\x1b[31mred: 1\n")],
           r"red")
    # --- URDF ---------------------------------------------------------------
    k = "URDF"
    s.case(k, "mass 'heavy'", ["urdf", "--robot", s.urdf_robot("u1", '<mass value="0.646"/>',
                                                                '<mass value="heavy"/>')], r"not a finite number")
    s.case(k, "mass 'inf'", ["urdf", "--robot", s.urdf_robot("u2", '<mass value="0.646"/>', '<mass value="inf"/>')],
           r"not a finite number")
    s.case(k, "iyy 'big'", ["urdf", "--robot", s.urdf_robot("u3", 'iyy="0.004295"', 'iyy="big"')],
           r"iyy=\"big\"")
    s.case(k, "xyz with two numbers", ["urdf", "--robot", s.urdf_robot("u4", 'xyz="0.31 0 0"', 'xyz="0.31 0"')],
           r"3 finite numbers")
    s.case(k, "50 000 nested elements", ["urdf", "--robot", s.urdf_robot(
        "u5", "</robot>", "<a>" * 50000 + "</a>" * 50000 + "</robot>")], r"nested deeper")
    s.case(k, "XML syntax", ["urdf", "--robot", s.urdf_robot("u6", "</robot>", "</robbot>")], r"XML error")
    s.case(k, "escape bytes in a value", ["urdf", "--robot", s.urdf_robot(
        "u7", '<mass value="0.646"/>', '<mass value="\x1b]0;pwned\x07"/>')], r"not a finite number")
    # --- run files ----------------------------------------------------------
    k = "run file (YAML)"
    hold = "robot: %s\nduration: 0.1\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\nplant: {method: ode}\n" % r
    s.case(k, "duplicate controller", ["run", "--config", s.file("run1.yaml", hold + "controller: {type: pid}\n")],
           r"duplicate key")
    s.case(k, "prefault_stack_kib 8192", ["run", "--config", s.file("run2.yaml", hold + "timing: {prefault_stack_kib: 8192}\n")],
           r"prefault_stack_kib")
    s.case(k, "prefault_stack_kib -1", ["run", "--config", s.file("run3.yaml", hold + "timing: {prefault_stack_kib: -1}\n")],
           r"prefault_stack_kib")
    s.case(k, "duration 1e17", ["run", "--config", s.file("run4.yaml", hold.replace("duration: 0.1", "duration: 1e17"))],
           r"duration")
    s.case(k, "duration nan", ["run", "--config", s.file("run5.yaml", hold.replace("duration: 0.1", "duration: .nan"))],
           r"duration")
    s.case(k, "stroke wider than the robot's", ["run", "--config", s.file("run6.yaml", hold + "limits: {slider_max: 2}\n")],
           r"narrow the stroke")
    s.case(k, "speed limit below the reference's", ["run", "--config", s.file(
        "run7.yaml", "robot: %s\nduration: 3\ntrajectory: {type: huang2025_smc}\ncontroller: {type: sliding_mode}\n"
        "plant: {method: ode}\nlimits: {force_max: 1000, slider_speed_max: 0.05}\n" % r)], r"slider_speed_max")
    s.case(k, "end-stop stiffness -1", ["run", "--config", s.file(
        "run8.yaml", hold.replace("plant: {method: ode}", "plant: {method: ode, end_stops: {stiffness: -1}}"))],
        r"plant.end_stops.stiffness")
    s.case(k, "--duration 1e16", ["run", "--config", s.file("run9.yaml", hold), "--duration", "1e16"], r"duration")
    # --- CSV inputs ---------------------------------------------------------
    k = "CSV"
    s.file("g.csv", "t,z,alpha,beta\n0,0.001,0,0\n1e-9,0.002,0,0\n2,0.001,0,0\n")
    s.case(k, "glitch trajectory", ["run", "--config", s.file("g.yaml", "robot: %s\nduration: 1.0\n"
                                    "trajectory: {type: csv, file: g.csv}\ncontroller: {type: sliding_mode}\n"
                                    "plant: {method: ode}\nlimits: {force_max: 1000}\n" % r)],
           r"at t = .* the reference needs")
    rows = ["t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta"]
    for i in range(201):
        t = 0.01 * i
        rows.append("%r,%r,0,0,%r,0,0,%r,0,0" % (t, 0.01 * t * t, 0.02 * t, 20.0))
    s.file("ddz.csv", "\n".join(rows) + "\n")
    s.case(k, "ddz contradicting z", ["run", "--config", s.file("ddz.yaml", "robot: %s\nduration: 1.0\n"
                                      "trajectory: {type: csv, file: ddz.csv}\ncontroller: {type: sliding_mode}\n"
                                      "plant: {method: ode}\n" % r)], r"'ddz' .* contradicts")
    s.file("vel.csv", "t,z,alpha,beta,dz,dalpha,dbeta\n0,0,0,0,nan,0,0\n1,0,0,0,0,0,0\n")
    s.case(k, "velocity columns only (NaN)", ["run", "--config", s.file("vel.yaml", "robot: %s\nduration: 0.5\n"
                                               "trajectory: {type: csv, file: vel.csv}\ncontroller: {type: decoupling}\n"
                                               "plant: {method: ode}\n" % r)], r"not all six")
    s.case(k, "80 000 columns", ["ik", "--robot", r, "--in", s.file(
        "wide.csv", ",".join("c%d" % i for i in range(80000)) + "\n")], r"more than 4096 columns", timeout=10)
    s.case(k, "escape bytes in a cell", ["ik", "--robot", r, "--in", s.file(
        "esc.csv", "z,alpha,beta\n0,\x1b[2J,0\n")], r"is not a number")
    s.case(k, "ddz = 1e308 (pkm id)", ["id", "--robot", r, "--in", s.file(
        "id.csv", "t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n0,0,0,0,0,0,0,1e308,0,0\n")],
        r"rows failed")
    s.case(k, "force CSV with t = nan", ["sim", "--robot", r, "--duration", "0.1", "--force-csv", s.file(
        "f.csv", "t,F1,F2,F3\nnan,0,0,0\n"), "--out", s.file("sim-out.csv", "")], r"'t' is not finite")
    # --- files that are not files ------------------------------------------
    k = "file kinds and sizes"
    fifo = s.work / "fifo"
    if not fifo.exists():
        os.mkfifo(fifo)
    s.case(k, "robot /dev/zero", ["urdf", "--robot", "/dev/zero"], r"character device", timeout=10)
    s.case(k, "robot a FIFO", ["urdf", "--robot", str(fifo)], r"a FIFO", timeout=10)
    s.case(k, "robot a directory", ["urdf", "--robot", str(s.work)], r"is a directory")
    s.case(k, "run file /dev/zero", ["run", "--config", "/dev/zero"], r"character device", timeout=10)
    s.case(k, "CSV /dev/zero", ["ik", "--robot", r, "--in", "/dev/zero"], r"character device", timeout=10)
    s.case(k, "robot file of 2 MiB", ["urdf", "--robot", s.file("big.yaml", "#" * (2 << 20))], r"larger than the limit")
    # --- flags --------------------------------------------------------------
    k = "flags and work"
    s.case(k, "sim --duration 1e300", ["sim", "--robot", r, "--duration", "1e300", "--out", "x.csv"], r"rows, above the limit")
    s.case(k, "sim --gravity nan", ["sim", "--robot", r, "--duration", "0.1", "--gravity", "nan", "--out", "x.csv"],
           r"--gravity")
    s.case(k, "excite --rate 1e12", ["excite", "--robot", r, "--duration", "10", "--rate", "1e12", "--out", "x.csv"], r"rows, above the limit",
           timeout=20)
    s.case(k, "workspace 1e5 × 1e5 grid", ["workspace", "--robot", r, "--alpha", "-5:5:100000", "--beta", "-5:5:100000",
                                          "--out", "w.csv"], r"rows, above the limit", timeout=20)
    s.case(k, "drive-sim --fault 0@nan", ["drive-sim", "--robot", r, "--fault", "0@nan"], r"--fault")
    s.case(k, "drive-sim --fault :ZZ", ["drive-sim", "--robot", r, "--fault", "0@1:ZZ"], r"--fault")
    s.case(k, "run --out a directory", ["run", "--config", s.file("run10.yaml", hold), "--out", str(s.work)],
           r"is a directory")
    s.case(k, "identify --out in a missing directory", ["identify", "--robot", r, "--log", "missing.csv", "--out",
                                                       "no/such/dir/x.yaml"], r"--out: the directory")
    s.case(k, "unwritable --plot named as the image", ["sim", "--robot", r, "--duration", "0.01", "--out", "p.csv",
                                                       "--plot", "/proc/x.png"], r"/proc/x\.png: cannot write the plot")
    keep = s.file("keep.csv", "t,z\n0,1\n")
    s.case(k, "sim into a missing directory keeps nothing half-written", ["sim", "--robot", r, "--duration", "0.01",
                                                                           "--out", "no/such/dir/x.csv"],
           r"--out: the directory", keep=keep)

    # Issue #16, one command line: one value parser (a bare angle is rad), names
    # that are not there get the closest one, inputs refused before the work.
    k = "command line"
    s.case(k, "workspace grid in degrees without deg (the spelling before issue #16)",
           ["workspace", "--robot", r, "--alpha", "-45:45:91", "--out", "w16.csv"], r"more than a full turn")
    s.case(k, "fk --guess with a nan", ["fk", "--robot", r, "--in", s.file("h16.csv", "h1,h2,h3\n0.4,0.4,0.4\n"),
                                        "--guess", "0,nan,0"], r"--guess: 'nan' is not finite")
    s.case(k, "sim --start with an empty value", ["sim", "--robot", r, "--duration", "0.01", "--start", "0,,0",
                                                   "--out", "s16.csv"], r"--start: '' is not a number")
    s.case(k, "drive-sim --alpha 400deg", ["drive-sim", "--robot", r, "--alpha", "400deg"], r"more than a full turn")
    s.case(k, "mistyped subcommand", ["wrokspace", "--robot", r], r"did you mean 'pkm workspace'")
    s.case(k, "mistyped option", ["ik", "--robto", r, "--in", "x.csv"], r"did you mean '--robot'")
    s.case(k, "unknown robot name", ["info", "--robot", "huang2052"], r"did you mean 'huang2025'.*shipped robots: ")
    s.case(k, "run --plot without --out", ["run", "--config", s.file("run16.yaml", hold), "--plot", "p16.png"],
           r"--plot needs --out")
    s.case(k, "--plot of an unknown image type", ["workspace", "--robot", r, "--out", "w16.csv", "--plot", "w16.jpg"],
           r"unknown image type '\.jpg'")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pkm", required=True, help="the pkm binary")
    ap.add_argument("--table", help="write the Markdown table here")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every case is a clear error")
    args = ap.parse_args()
    pkm = str(Path(args.pkm).resolve())
    with tempfile.TemporaryDirectory(prefix="pkm-hostile-") as work:
        s = Sweep(pkm, work)
        build_cases(s)
    classes = []
    for klass, *_ in s.cases:
        if klass not in classes:
            classes.append(klass)
    outcomes = ["clear error", "crash", "hang", "silent-wrong"]
    lines = ["| input class | tried | " + " | ".join(outcomes) + " |", "|---|---|" + "---|" * len(outcomes)]
    for klass in classes:
        mine = [c for c in s.cases if c[0] == klass]
        counts = [sum(1 for c in mine if c[2] == o) for o in outcomes]
        lines.append("| %s | %d | %s |" % (klass, len(mine), " | ".join(str(n) for n in counts)))
    total = [sum(1 for c in s.cases if c[2] == o) for o in outcomes]
    lines.append("| **all** | %d | %s |" % (len(s.cases), " | ".join(str(n) for n in total)))
    detail = ["", "| class | case | outcome | what pkm said |", "|---|---|---|---|"]
    for klass, name, outcome, what in s.cases:
        detail.append("| %s | %s | %s | %s |" % (klass, name, outcome, what.replace("|", "\\|")))
    text = "\n".join(lines + detail) + "\n"
    print(text)
    if args.table:
        Path(args.table).write_text(
            "# Hostile inputs against pkm\n\nGenerated by `scripts/hostile-inputs.py --pkm build-ci/apps/pkm "
            "--table docs/results/hostile-inputs.md` (issue #18; docs/robustness.md). Every case is an input that "
            "must be refused with a clear error.\n\n" + text)
    bad = [c for c in s.cases if c[2] != "clear error"]
    if args.check and bad:
        for c in bad:
            print("NOT CLEAR: %s / %s: %s (%s)" % c, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
