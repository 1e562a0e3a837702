#!/usr/bin/env python3
"""Interop test: the pkm CANopen master (C++, SocketcandTransport) against
three python `canopen` LocalNodes acting as CiA 402 drives in CST, CSP or CSV,
through a small socketcand raw-mode TCP hub on 127.0.0.1 (rt_can_anchors.md §3.5).

LocalNode gives SDO server, NMT slave and heartbeat producer; this harness
adds what it lacks: SYNC-triggered TPDOs (from the mapping the master wrote
into 0x1A00/0x1A01), RPDO application at SYNC (0x1600, any mapping of 8/16/32
bit objects), a CiA 402 state machine, homing methods 35/37 (current
position), 0x6502 supported drive modes, and a stated inner loop per mode,
applied at each SYNC in Operation enabled (x = 0x6064, v = 0x606C before the SYNC):
  CST  0x6077 = clamp(0x6071); toy plant x += 0x6077, v = 10 · 0x6077
  CSP  0x6077 = clamp(kp · (0x607A − x)), kp = 1 ‰/count; then x = 0x607A
       (ideal position loop), v = 1000 · (0x607A − x_before)  [T = 1 ms, 0x60C2]
  CSV  0x6077 = clamp(floor((0x60FF − v) / 16)), kv = 1/16 ‰ per count/s;
       then v = 0x60FF (ideal velocity loop), x = x_start + floor(Σ 0x60FF / 1000)
clamp = ±0x6072. interop_master.cpp checks the same formulas on the TPDO of
each SYNC; this harness also records the target of every RPDO applied and
compares it with the lines "sent NODE SYNC TARGET" the master prints.
Bounded in time; stops by itself.

usage: canopen_peer.py MASTER_BINARY [--cycles N] [--timeout S] [--mode cst|csp|csv]
         [--nodes 1,2,3] [--supported-modes 0x3A0] [--supported-modes-of NODE=MASK ...]
         [--homing METHOD] [--expect-refusal NODE]
"""
import argparse
import socket
import struct
import subprocess
import sys
import threading
import time

import canopen
from canopen.objectdictionary import (ODRecord, ODVariable, UNSIGNED8, UNSIGNED16, UNSIGNED32,
                                      INTEGER8, INTEGER16, INTEGER32, VISIBLE_STRING, DOMAIN)

DEVICE_NAME = "PySim CiA402 drive v1"  # 21 bytes: segmented upload


# --- hub: socketcand raw mode, every "< send >" goes to every other raw client ---
class Hub:
    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.port = self.sock.getsockname()[1]
        self.clients = []  # [sock, raw]
        self.lock = threading.Lock()
        self.stop = False
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        self.sock.settimeout(0.2)
        while not self.stop:
            try:
                c, _ = self.sock.accept()
            except socket.timeout:
                continue
            c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            entry = [c, False]
            with self.lock:
                self.clients.append(entry)
            c.sendall(b"< hi >")
            threading.Thread(target=self._serve, args=(entry,), daemon=True).start()

    def _serve(self, entry):
        c = entry[0]
        buf = b""
        while not self.stop:
            try:
                data = c.recv(4096)
            except OSError:
                break
            if not data:
                break
            buf += data
            while b">" in buf:
                msg, buf = buf.split(b">", 1)
                msg = msg[msg.find(b"<") + 1:].strip().decode()
                parts = msg.split()
                if not parts:
                    continue
                if parts[0] == "open":
                    c.sendall(b"< ok >")
                elif parts[0] == "rawmode":
                    c.sendall(b"< ok >")
                    time.sleep(0.05)  # python-can reads "< ok >" alone
                    entry[1] = True
                elif parts[0] == "send":
                    can_id, n = parts[1], int(parts[2], 16)
                    data_hex = "".join("%02X" % int(b, 16) for b in parts[3:3 + n])
                    t = time.time()
                    out = ("< frame %s %d.%06d %s >" % (can_id, int(t), int((t % 1) * 1e6), data_hex)).encode()
                    with self.lock:
                        targets = [e for e in self.clients if e is not entry and e[1]]
                    for e in targets:
                        try:
                            e[0].sendall(out)
                        except OSError:
                            pass
        with self.lock:
            if entry in self.clients:
                self.clients.remove(entry)


# --- a CiA 402 drive on a LocalNode ---------------------------------------------
def var(name, index, sub, dtype, value, access="rw"):
    v = ODVariable(name, index, sub)
    v.data_type = dtype
    v.access_type = access
    v.default = value
    return v


def record(od, name, index, members):
    r = ODRecord(name, index)
    for sub, (n, dtype, value) in enumerate(members):
        r.add_member(var(n, index, sub, dtype, value, "ro" if sub == 0 and index in (0x60C2,) else "rw"))
    od.add_object(r)


MODES = {"csp": 8, "csv": 9, "cst": 10}
TARGET = {8: (0x607A, 32), 9: (0x60FF, 32), 10: (0x6071, 16)}  # the target object of each mode


def build_od(node_id, supported_modes, position):
    od = canopen.ObjectDictionary()
    for v in [var("Device type", 0x1000, 0, UNSIGNED32, 0x00020192, "ro"),
              var("Error register", 0x1001, 0, UNSIGNED8, 0, "ro"),
              var("COB-ID SYNC", 0x1005, 0, UNSIGNED32, 0x80),
              var("Cycle period", 0x1006, 0, UNSIGNED32, 0),
              var("Device name", 0x1008, 0, VISIBLE_STRING, DEVICE_NAME, "const"),
              var("Heartbeat producer", 0x1017, 0, UNSIGNED16, 0),
              var("User domain", 0x2000, 0, DOMAIN, b""),
              var("Abort connection", 0x6007, 0, INTEGER16, 1),
              var("Error code", 0x603F, 0, UNSIGNED16, 0, "ro"),
              var("Controlword", 0x6040, 0, UNSIGNED16, 0),
              var("Statusword", 0x6041, 0, UNSIGNED16, 0x0250, "ro"),
              var("Quick stop option", 0x605A, 0, INTEGER16, 2),
              var("Modes of operation", 0x6060, 0, INTEGER8, 0),
              var("Modes display", 0x6061, 0, INTEGER8, 0, "ro"),
              var("Position actual", 0x6064, 0, INTEGER32, position, "ro"),
              var("Velocity actual", 0x606C, 0, INTEGER32, 0, "ro"),
              var("Target torque", 0x6071, 0, INTEGER16, 0),
              var("Max torque", 0x6072, 0, UNSIGNED16, 1000),
              var("Torque actual", 0x6077, 0, INTEGER16, 0, "ro"),
              var("Target position", 0x607A, 0, INTEGER32, 0),
              var("Home offset", 0x607C, 0, INTEGER32, 0),
              var("Homing method", 0x6098, 0, INTEGER8, 0),
              var("Target velocity", 0x60FF, 0, INTEGER32, 0),
              var("Supported drive modes", 0x6502, 0, UNSIGNED32, supported_modes, "ro")]:
        od.add_object(v)
    record(od, "Consumer heartbeat", 0x1016, [("n", UNSIGNED8, 1), ("c1", UNSIGNED32, 0)])
    record(od, "RPDO1 comm", 0x1400, [("n", UNSIGNED8, 2), ("cob", UNSIGNED32, 0x200 + node_id), ("type", UNSIGNED8, 255)])
    record(od, "RPDO1 map", 0x1600, [("n", UNSIGNED8, 0)] + [("m%d" % i, UNSIGNED32, 0) for i in range(1, 5)])
    for k in range(2):
        record(od, "TPDO%d comm" % (k + 1), 0x1800 + k,
               [("n", UNSIGNED8, 2), ("cob", UNSIGNED32, 0x80000000 | (0x180 + 0x100 * k + node_id)), ("type", UNSIGNED8, 255)])
        record(od, "TPDO%d map" % (k + 1), 0x1A00 + k, [("n", UNSIGNED8, 0)] + [("m%d" % i, UNSIGNED32, 0) for i in range(1, 5)])
    record(od, "Homing speeds", 0x6099, [("n", UNSIGNED8, 2), ("switch", UNSIGNED32, 0), ("zero", UNSIGNED32, 0)])
    record(od, "Interpolation period", 0x60C2, [("n", UNSIGNED8, 2), ("units", UNSIGNED8, 1), ("index", INTEGER8, -2)])
    return od


SIZES = {1: "B", 2: "H", 4: "I"}


def floor_div(a, b):
    return a // b  # python floors; interop_master.cpp's floor_div does the same


class Drive:
    def __init__(self, network, node_id, mode, supported_modes, position):
        self.id = node_id
        self.mode = mode  # the cyclic mode this drive plays (8, 9, 10)
        self.node = canopen.LocalNode(node_id, build_od(node_id, supported_modes, position))
        network.add_node(self.node)
        self.network = network
        self.state = "SOD"
        self.last_cw = 0
        self.rpdo = None
        self.syncs = self.rpdos = self.tpdos = 0
        self.position = position          # 0x6064, counts
        self.velocity = 0                 # 0x606C, counts/s
        self.csv_base, self.csv_sum = position, 0  # CSV: x = base + floor(Σ 0x60FF / 1000)
        self.targets = {}                 # SYNC number → the target applied at it
        self.homing_starts, self.homed, self.homing_error = 0, False, False
        self.refused_mode_writes = []
        self.order_errors = []
        self.node.add_write_callback(self.on_write)
        network.subscribe(0x80, self.on_sync)
        network.subscribe(0x200 + node_id, self.on_rpdo)

    def u(self, index, sub, size=4, signed=False):
        raw = self.node.data_store.get(index, {}).get(sub)
        if raw is None:
            raw = self.node.get_data(index, sub)
        fmt = "<" + (SIZES[size].lower() if signed else SIZES[size])
        return struct.unpack(fmt, bytes(raw[:size]).ljust(size, b"\0"))[0]

    def put(self, index, sub, value, size, signed=False):
        fmt = "<" + (SIZES[size].lower() if signed else SIZES[size])
        self.node.data_store.setdefault(index, {})[sub] = struct.pack(fmt, value)

    def on_write(self, index, subindex, od, data):
        # The mapping order drives enforce (CANopenNode): record violations.
        if index in (0x1600, 0x1A00, 0x1A01):
            comm = index - 0x200
            if not (self.u(comm, 1) >> 31):
                self.order_errors.append("0x%04X:%d written while the PDO is enabled" % (index, subindex))
            if subindex > 0 and self.u(index, 0, 1) != 0:
                self.order_errors.append("0x%04X:%d written with a non-zero count" % (index, subindex))
        if index in (0x1400, 0x1800, 0x1801) and subindex == 1:
            value = struct.unpack("<I", bytes(data))[0]
            if not (value >> 31) and self.u(index + 0x200, 0, 1) == 0:
                self.order_errors.append("0x%04X enabled with an empty mapping" % index)
        if index == 0x6060:
            mode = struct.unpack("<b", bytes(data))[0]
            if not (1 <= mode <= 10) or not (self.u(0x6502, 0) >> (mode - 1)) & 1:
                self.refused_mode_writes.append(mode)  # a drive refuses a mode 0x6502 lacks
                raise canopen.SdoAbortedError(0x06090030)  # value range exceeded
            self.put(0x6061, 0, mode, 1, True)
        if index == 0x6040:  # by SDO before NMT start (homing); cyclic controlwords come by RPDO
            self.step402(struct.unpack("<H", bytes(data))[0])

    def on_rpdo(self, can_id, data, timestamp):
        self.rpdo = bytes(data)

    def step402(self, cw):
        edge = (cw & 0x80) and not (self.last_cw & 0x80)
        homing_edge = (cw & 0x10) and not (self.last_cw & 0x10)
        self.last_cw = cw
        s = self.state
        shutdown = (cw & 0x87) == 0x06
        switch_on = (cw & 0x8F) == 0x07
        enable = (cw & 0x8F) == 0x0F
        dv = (cw & 0x82) == 0x00
        qs = (cw & 0x86) == 0x02
        if s == "SOD" and shutdown:
            s = "RTSO"
        elif s == "RTSO":
            s = "SOD" if dv or qs else ("SO" if switch_on or enable else s)
        elif s == "SO":
            s = "SOD" if dv or qs else ("RTSO" if shutdown else ("OE" if enable else s))
        elif s == "OE":
            s = "SOD" if dv else ("QSA" if qs else ("RTSO" if shutdown else ("SO" if switch_on else s)))
        elif s == "QSA":
            s = "SOD" if dv else ("OE" if enable and self.u(0x605A, 0, 2, True) >= 5 else s)
        elif s == "FAULT" and edge:
            s = "SOD"
        self.state = s
        mode = self.u(0x6061, 0, 1, True)
        if s == "OE" and homing_edge and mode == 6:
            self.start_homing()
        sw = {"SOD": 0x0250, "RTSO": 0x0231, "SO": 0x0233, "OE": 0x0237, "QSA": 0x0217, "FAULT": 0x0218}[s]
        if s == "OE" and mode == 6:
            sw |= (0x1400 if self.homed else 0) | (0x2000 if self.homing_error else 0)  # attained + reached, error
        elif s == "OE" and 8 <= mode <= 10:
            sw |= 0x1000  # bit 12: the drive follows the cyclic set-point
        self.put(0x6041, 0, sw, 2)

    def start_homing(self):
        # CiA 402 §9.5: methods 35 and 37 home on the current position (0x6064 := 0x607C).
        self.homing_starts += 1
        self.homed = self.homing_error = False
        if self.u(0x6098, 0, 1, True) in (35, 37):
            self.position = self.csv_base = self.u(0x607C, 0, 4, True)
            self.csv_sum = 0
            self.put(0x6064, 0, self.position, 4, True)
            self.homed = True
        else:
            self.homing_error = True  # a method this drive does not have

    def mapped(self, mapindex):
        for sub in range(1, self.u(mapindex, 0, 1) + 1):
            m = self.u(mapindex, sub)
            yield m >> 16, (m >> 8) & 0xFF, (m & 0xFF) // 8

    def inner_loop(self):
        """The stated inner loop of the module docstring, once per SYNC."""
        lim = self.u(0x6072, 0, 2)
        clamp = lambda t: max(-lim, min(lim, t))
        x, v, torque = self.position, self.velocity, 0
        if self.state == "OE" and self.u(0x6061, 0, 1, True) == self.mode:
            if self.mode == 10:
                torque = clamp(self.u(0x6071, 0, 2, True))
                x, v = x + torque, 10 * torque  # a toy plant: counts follow the torque integral
            elif self.mode == 8:
                target = self.u(0x607A, 0, 4, True)
                torque = clamp(target - x)
                x, v = target, 1000 * (target - x)
            else:
                target = self.u(0x60FF, 0, 4, True)
                torque = clamp(floor_div(target - v, 16))
                self.csv_sum += target
                x, v = self.csv_base + floor_div(self.csv_sum, 1000), target
        else:
            v = 0
        self.position, self.velocity = x, v
        self.put(0x6077, 0, torque, 2, True)
        self.put(0x6064, 0, x, 4, True)
        self.put(0x606C, 0, v, 4, True)

    def on_sync(self, can_id, data, timestamp):
        if self.node.nmt.state != "OPERATIONAL":
            return
        self.syncs += 1
        if self.rpdo is not None:  # synchronous RPDO: applied at SYNC
            off = 0
            for index, sub, size in self.mapped(0x1600):
                self.node.data_store.setdefault(index, {})[sub] = self.rpdo[off:off + size]
                off += size
            self.rpdo = None
            self.rpdos += 1
            index, bits = TARGET[self.mode]
            self.targets[self.syncs] = self.u(index, 0, bits // 8, True)
            self.step402(self.u(0x6040, 0, 2))
        self.inner_loop()
        for k in range(2):
            cob, ttype = self.u(0x1800 + k, 1), self.u(0x1800 + k, 2, 1)
            if cob >> 31 or not (1 <= ttype <= 240) or self.syncs % ttype:
                continue
            payload = b"".join(bytes(self.node.get_data(i, s))[:n] for i, s, n in self.mapped(0x1A00 + k))
            self.network.send_message(cob & 0x7FF, payload)
            self.tpdos += 1


def parse_int_list(text):
    return [int(x, 0) for x in text.split(",") if x]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("master")
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--timeout", type=float, default=90)
    ap.add_argument("--mode", choices=sorted(MODES), default="cst")
    ap.add_argument("--nodes", type=parse_int_list, default=[1, 2, 3])
    ap.add_argument("--supported-modes", type=lambda t: int(t, 0), default=0x3A0,
                    help="0x6502 of every drive (default hm|csp|csv|cst)")
    ap.add_argument("--supported-modes-of", action="append", default=[], metavar="NODE=MASK",
                    help="0x6502 of one drive")
    ap.add_argument("--homing", type=int, default=0, help="the master homes with this 0x6098 method first")
    ap.add_argument("--expect-refusal", type=int, default=0, metavar="NODE",
                    help="the master must refuse NODE's 0x6502 at start-up (kModeNotSupported)")
    args = ap.parse_args()
    mode = MODES[args.mode]
    per_node = {int(k, 0): int(v, 0) for k, v in (x.split("=") for x in args.supported_modes_of)}

    hub = Hub()
    drives = []
    networks = []
    for node_id in args.nodes:
        net = canopen.Network()
        net.connect(interface="socketcand", host="127.0.0.1", port=hub.port, channel="can0", tcp_tune=True)
        networks.append(net)
        # Positions beyond 16 bits (and beyond 24 bits after CSP homing): a
        # truncated 32-bit object shows.
        drives.append(Drive(net, node_id, mode, per_node.get(node_id, args.supported_modes), 1_000_000 * node_id))
    time.sleep(0.2)
    cmd = [args.master, str(hub.port), str(args.cycles), "--mode", args.mode,
           "--nodes", ",".join(str(n) for n in args.nodes)]
    if args.homing:
        cmd += ["--homing", str(args.homing)]
    if args.expect_refusal:
        cmd += ["--expect-refusal", str(args.expect_refusal)]
    t0 = time.time()
    try:
        proc = subprocess.run(cmd, timeout=args.timeout, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        out, rc = proc.stdout, proc.returncode
    except subprocess.TimeoutExpired as e:
        out, rc = (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or ""), -1
        out += "\nmaster timed out after %.0f s" % args.timeout
    # "sent NODE SYNC TARGET": the set-points the master gave set_target, by SYNC number.
    sent = {}
    for line in out.splitlines():
        if line.startswith("sent "):
            node, sync, target = (int(x) for x in line.split()[1:4])
            sent.setdefault(node, {})[sync] = target
        else:
            print(line)
    elapsed = time.time() - t0

    failures = []
    if rc != 0:
        failures.append("master exit code %d" % rc)
    if args.expect_refusal:
        failures += check_refusal(args, mode, drives, out)
    else:
        failures += check_run(args, mode, drives, sent)
    for d in drives:
        print("peer node %d (%s, 0x6502 = 0x%X): %d SYNC, %d RPDO, %d TPDO, %d targets checked, final %s, NMT %s"
              % (d.id, args.mode, d.u(0x6502, 0), d.syncs, d.rpdos, d.tpdos, len(sent.get(d.id, {})), d.state,
                 d.node.nmt.state))
    for d in drives:
        d.node.nmt.stop_heartbeat()
    for net in networks:
        net.disconnect()
    hub.stop = True
    print("interop %s nodes %s: %.1f s, %s" % (args.mode, ",".join(map(str, args.nodes)), elapsed,
                                              "PASS" if not failures else "FAIL"))
    for f in failures:
        print("  FAIL:", f)
    return 0 if not failures else 1


def check_run(args, mode, drives, sent):
    failures = []
    pattern = bytes((7 * i + 3) & 0xFF for i in range(40))
    target_index, target_bits = TARGET[mode]
    for d in drives:
        n = "node %d" % d.id
        ds = d.node.data_store
        checks = {
            "0x1600:1": (d.u(0x1600, 1), 0x60400010), "0x1600:2": (d.u(0x1600, 2), target_index << 16 | target_bits),
            "0x1600:0": (d.u(0x1600, 0, 1), 2), "0x1A00:0": (d.u(0x1A00, 0, 1), 3),
            "0x1A00:1": (d.u(0x1A00, 1), 0x60410010), "0x1A00:2": (d.u(0x1A00, 2), 0x60640020),
            "0x1A00:3": (d.u(0x1A00, 3), 0x60770010), "0x1800:1": (d.u(0x1800, 1), 0x180 + d.id),
            "0x1400:1": (d.u(0x1400, 1), 0x200 + d.id), "0x1800:2": (d.u(0x1800, 2, 1), 1),
            "0x6060": (d.u(0x6060, 0, 1, True), mode), "0x6061": (d.u(0x6061, 0, 1, True), mode),
            "0x60C2:1": (d.u(0x60C2, 1, 1), 1),
            "0x60C2:2": (d.u(0x60C2, 2, 1, True), -3), "0x1017": (d.u(0x1017, 0, 2), 100),
            "0x1006": (d.u(0x1006, 0), 1000), "0x605A": (d.u(0x605A, 0, 2, True), 6),
        }
        if args.homing:
            checks["0x6098"] = (d.u(0x6098, 0, 1, True), args.homing)
            checks["homing starts"] = (d.homing_starts, 1)
            checks["homing attained"] = (int(d.homed), 1)
        for key, (got, want) in checks.items():
            if got != want:
                failures.append("%s %s = 0x%X, expected 0x%X" % (n, key, got, want))
        failures += ["%s: %s" % (n, e) for e in d.order_errors]
        if d.refused_mode_writes:
            failures.append("%s: 0x6060 writes refused: %s" % (n, d.refused_mode_writes))
        if d.syncs < args.cycles or d.rpdos < args.cycles:
            failures.append("%s: %d SYNCs, %d RPDOs (< %d)" % (n, d.syncs, d.rpdos, args.cycles))
        if d.state != "QSA":
            failures.append("%s: final state %s, expected QSA after the master's quick stop" % (n, d.state))
        if d.id == args.nodes[0] and bytes(ds.get(0x2000, {}).get(0, b"")) != pattern:
            failures.append("%s: 0x2000 does not hold the 40-byte segmented download" % n)
        # Every set-point the master sent arrived intact in the target object at the SYNC it was sent with.
        mine = sent.get(d.id, {})
        if len(mine) != args.cycles:
            failures.append("%s: the master reported %d set-points, expected %d" % (n, len(mine), args.cycles))
        bad = [(k, v, d.targets.get(k)) for k, v in sorted(mine.items()) if d.targets.get(k) != v]
        if bad:
            k, v, got = bad[0]
            failures.append("%s: %d of %d set-points differ in 0x%04X; first at SYNC %d: sent %d, applied %s"
                            % (n, len(bad), len(mine), target_index, k, v, got))
    return failures


MODE_NAMES = {8: "CSP", 9: "CSV", 10: "CST"}


def check_refusal(args, mode, drives, out):
    failures = []
    node = args.expect_refusal
    d = next((d for d in drives if d.id == node), None)
    if d is None:
        return ["--expect-refusal %d: not one of --nodes" % node]
    if (d.u(0x6502, 0) >> (mode - 1)) & 1:
        failures.append("node %d: 0x6502 = 0x%X has the %s bit: nothing to refuse" % (node, d.u(0x6502, 0), args.mode))
    # The master's format_error, word for word (the master asserts it too).
    want = ("axis %d (node %d): mode of operation not supported by the drive: 0x6502 = 0x%08X lacks bit %d (%s, 0x6060 = %d)"
            % (args.nodes.index(node), node, d.u(0x6502, 0), mode - 1, MODE_NAMES[mode], mode))
    if want not in out:
        failures.append("the master's output lacks the error text \"%s\"" % want)
    for d in drives:
        n = "node %d" % d.id
        # The master stops in its SDO start-up: no NMT start, no SYNC, no PDO.
        if d.node.nmt.state == "OPERATIONAL" or d.syncs or d.rpdos:
            failures.append("%s: NMT %s, %d SYNCs, %d RPDOs after a refused start-up (expected none)"
                            % (n, d.node.nmt.state, d.syncs, d.rpdos))
        if d.state != "SOD":
            failures.append("%s: state %s, expected Switch on disabled" % (n, d.state))
        if d.id == args.expect_refusal:
            # Refused before any write: the mode was never asked for, no PDO was touched.
            if d.u(0x6060, 0, 1, True) != 0 or d.refused_mode_writes:
                failures.append("%s: 0x6060 written (%d, refused %s) after the 0x6502 check failed"
                                % (n, d.u(0x6060, 0, 1, True), d.refused_mode_writes))
            if d.u(0x1400, 1) != 0x200 + d.id or d.u(0x1600, 0, 1):  # still the power-on values
                failures.append("%s: RPDO configured after the 0x6502 check failed" % n)
    return failures


if __name__ == "__main__":
    sys.exit(main())
