#!/usr/bin/env python3
"""Writes the committed seed corpora of the wind-layer harnesses (fuzz_wind_triangle,
fuzz_wind_ekf, fuzz_spsa_wind_tracker) and of the ULog reader (fuzz_ulog) into
tests/fuzz/corpus/<harness>/seed-<name>.

Deterministic: no randomness, the same bytes on every run. Each seed is a plausible flight
encoded in the byte format of fuzz_input.hpp's Input (a 16-bit fraction of the field's scale
behind a selector byte below 160), so that the fuzzer starts past the rejections: a filter
that initializes and fuses, a tracker whose window fills. The ULog seeds are tiny valid files
written here (PX4's "ULog File Format"), each message type at least once. Usage:
tests/fuzz/make_seeds.py
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


class Enc:
    """The inverse of fuzz::Input: appends what each read consumes."""

    def __init__(self, single):
        self.b = bytearray([1 if single else 0])  # LEEWAY_FUZZ_FLOAT_AND_DOUBLE: odd = float

    def byte(self, v):
        self.b.append(v & 0xFF)

    def boolean(self, v):
        self.byte(1 if v else 0)

    def range(self, lo, v):
        self.byte(v - lo)

    def scalar(self, v, scale):
        raw = max(-32768, min(32767, int(round(v / scale * 32768))))
        u = raw & 0xFFFF
        self.b += bytes([0, u >> 8, u & 0xFF])

    def vector(self, vs, scale):
        for v in vs:
            self.scalar(v, scale)


WIND = (3.0, -2.0)  # north, east [m/s]
TAS = 15.0


def flight(k):
    """Step k of a constant-rate turn (10 deg per step): yaw, ground velocity."""
    yaw = math.radians(10 * k)
    yaw = math.atan2(math.sin(yaw), math.cos(yaw))
    return yaw, (TAS * math.cos(yaw) + WIND[0], TAS * math.sin(yaw) + WIND[1], 0.0)


def reading(k):
    """The airspeed sensor at step k: the true airspeed with a +-0.1 m/s error (never frozen)."""
    return TAS + 0.05 * ((7 * k) % 5 - 2)


def euler(e, roll, pitch, yaw):
    e.scalar(roll, 1)
    e.scalar(pitch, 0.5)
    e.scalar(yaw, 4)


def attitude(e, roll, pitch, yaw):
    e.range(0, 1)  # from Euler angles
    euler(e, roll, pitch, yaw)


def kinematics(e, k):
    yaw, vg = flight(k)
    e.vector(vg, 30)
    attitude(e, 0.3, 0.05, yaw)
    e.vector((0.0, 0.01, 0.2), 1)
    e.vector((0.4, 0.0, -0.1), 1)
    return yaw, vg


def triangle_seeds():
    seeds = {}
    for single in (True, False):
        t = "f" if single else "d"
        e = Enc(single)  # the 3-D triangle, then its inverse
        e.range(0, 0)
        kinematics(e, 3)
        e.scalar(TAS, 40)
        e.scalar(0.04, 0.5)  # alpha
        e.scalar(0.01, 0.5)  # beta
        seeds["air-to-wind-" + t] = e
        e = Enc(single)
        e.range(0, 1)
        kinematics(e, 5)
        e.vector((WIND[0], WIND[1], 0.5), 20)
        seeds["wind-to-air-" + t] = e
        e = Enc(single)  # the Euler form and the Pitot-only form
        e.range(0, 2)
        yaw, vg = flight(7)
        e.vector(vg, 30)
        euler(e, -0.2, 0.1, yaw)
        e.vector((0.05, 0.0, -0.1), 1)
        e.vector((0.4, 0.0, -0.1), 1)
        e.scalar(TAS, 40)
        e.scalar(0.06, 0.5)
        e.scalar(0.0, 0.5)
        e.range(0, 3)
        e.vector(vg[:2], 30)
        e.scalar(yaw, 4)
        e.scalar(TAS, 40)
        seeds["euler-pitot-" + t] = e
        e = Enc(single)  # ISA density at 1500 m, then EAS 20 m/s -> TAS; p, T density
        e.range(0, 4)
        e.range(0, 0)
        e.scalar(1500, 6000)
        e.boolean(True)
        e.scalar(20, 40)
        e.range(0, 4)
        e.range(0, 1)
        e.scalar(85000, 1e5)
        e.scalar(275, 300)
        e.boolean(False)
        e.scalar(0.9, 1.2)
        e.scalar(25, 40)
        seeds["density-" + t] = e
    return seeds


def ekf_seeds():
    seeds = {}
    for single in (True, False):
        t = "f" if single else "d"
        for name, sideslip, gnss, params in (("airspeed", True, False, False), ("gnss", False, True, True)):
            e = Enc(single)
            if params:
                e.range(0, 7)  # WindEkf parameters: the defaults but a wider airspeed gate
                for i in range(19):
                    e.boolean(i == 4)
                    if i == 4:
                        e.scalar(4, 5)
                e.range(0, 10)  # GnssWindEstimator parameters: the defaults but a 2 m/s sd
                for i in range(8):
                    e.boolean(i == 5)
                    if i == 5:
                        e.scalar(2, 2)
            for k in range(36):
                yaw, vg = flight(k)
                e.range(0, 0)
                e.vector(vg, 30)
                e.range(0, 1)
                attitude(e, 0.3, 0.05, yaw)
                e.range(0, 2)
                e.scalar(reading(k), 40)
                e.range(0, 5)  # fuse_airspeed (the first initializes)
                if sideslip:
                    e.range(0, 6)
                    e.boolean(True)  # the synthetic zero
                if gnss:
                    e.range(0, 9)
                    e.scalar(0, 4)
                    e.boolean(True)  # the attitude's heading
                    e.range(0, 8)
                    e.range(0, 1)  # dt 0.1
                e.range(0, 4)
                e.range(0, 1)  # dt 0.1
            if gnss:
                e.range(0, 11)  # estimate
            seeds[name + "-" + t] = e
    return seeds


def tracker_seeds():
    seeds = {}
    for single in (True, False):
        t = "f" if single else "d"
        for form, window in (("paper", 64), ("engineered", 64), ("engineered", 8)):
            e = Enc(single)
            e.boolean(window == 64)
            e.boolean(form == "paper")
            for _ in range(4):
                e.boolean(False)  # default parameters
            e.byte(7)  # seed
            pos = [0.0, 5.0]
            for k in range(48):
                yaw, vg = flight(k)
                pos[0] += 0.1 * vg[0]
                pos[1] += 0.1 * vg[1]
                e.range(1, 4)  # four readings change
                e.range(0, 1)
                e.scalar(yaw, 4)
                e.range(0, 3)
                e.vector(vg, 30)
                e.range(0, 1)  # gnss valid
                e.range(0, 2)
                e.vector((pos[0], pos[1], -100.0), 1000)
                e.range(0, 4)
                e.scalar(reading(k), 30)
                e.range(0, 1)  # airspeed valid
                e.range(0, 1)  # dt 0.1
            seeds["%s-%d-%s" % (form, window, t)] = e
    return seeds


class ULog:
    """A tiny ULog file: the 16-byte header, then messages (uint16 size, uint8 type, payload)."""

    SYNC = bytes([0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12])

    def __init__(self, start_us=1000):
        self.b = bytearray(b"ULog\x01\x12\x35") + struct.pack("<BQ", 1, start_us)

    def msg(self, kind, payload):
        self.b += struct.pack("<HB", len(payload), ord(kind)) + payload

    def flags(self, incompat0=0, offset=0):
        self.msg("B", bytes(8) + bytes([incompat0]) + bytes(7) + struct.pack("<QQQ", offset, 0, 0))

    def key_value(self, kind, key, value, prefix=b""):
        k = key.encode()
        self.msg(kind, prefix + bytes([len(k)]) + k + value)


def vehicle_formats(u):
    """A nested type with an array and padding, and a topic of it."""
    u.msg("F", b"vec:float[3] xyz;uint8_t[4] _padding0;")
    u.msg("F", b"vehicle_attitude:uint64_t timestamp;float[4] q;vec rate;int8_t[2] flags;"
               b"bool ok;uint8_t[5] _padding0;")


def ulog_attitude(ts, k):
    return struct.pack("<Q4f3f4x2bB5x", ts, 1.0, 0.0, 0.0, 0.1 * k, 0.01, -0.02, 0.03, -1, k, 1)


def ulog_seeds():
    seeds = {}
    u = ULog()
    u.flags()
    vehicle_formats(u)
    u.key_value("I", "char[3] sys_name", b"PX4")
    u.key_value("I", "uint32_t ver_sw_release", struct.pack("<I", 17629184))
    u.key_value("M", "char[5] perf", b"top 1", b"\x00")
    u.key_value("M", "char[5] perf", b"top 2", b"\x01")
    u.key_value("P", "float ASPD_SCALE", struct.pack("<f", 1.0))
    u.key_value("P", "int32_t SYS_AUTOSTART", struct.pack("<i", 4001))
    u.key_value("Q", "float ASPD_SCALE", struct.pack("<f", 1.0), b"\x03")
    u.msg("A", struct.pack("<BH", 0, 0) + b"vehicle_attitude")
    u.msg("A", struct.pack("<BH", 1, 1) + b"vehicle_attitude")
    for k in range(4):
        u.msg("D", struct.pack("<H", k % 2) + ulog_attitude(2000 + 100 * k, k))
    u.msg("L", struct.pack("<BQ", ord("6"), 2100) + b"[commander] Takeoff detected")
    u.msg("C", struct.pack("<BHQ", ord("4"), 1, 2200) + b"tagged")
    u.key_value("P", "int32_t SYS_AUTOSTART", struct.pack("<i", 4002))
    u.msg("S", ULog.SYNC)
    u.msg("O", struct.pack("<H", 30))
    u.msg("R", struct.pack("<H", 1))
    u.msg("D", struct.pack("<H", 0) + ulog_attitude(2500, 5))
    seeds["all-messages"] = u

    # Appended data: the flag bit, an offset, a message cut at it, data after it.
    a = ULog()
    a.flags()
    vehicle_formats(a)
    a.msg("A", struct.pack("<BH", 0, 0) + b"vehicle_attitude")
    a.msg("D", struct.pack("<H", 0) + ulog_attitude(2000, 0))
    partial = struct.pack("<HB", 2 + len(ulog_attitude(0, 0)), ord("D")) + b"\x00\x00\x01\x02"
    offset = len(a.b) + len(partial)
    a.b[16:16 + 43] = struct.pack("<HB", 40, ord("B")) + bytes(8) + b"\x01" + bytes(7) + struct.pack("<QQQ", offset, 0, 0)
    a.b += partial
    a.msg("D", struct.pack("<H", 0) + ulog_attitude(2300, 3))
    seeds["appended"] = a
    return seeds


def main():
    for harness, seeds in (("fuzz_wind_triangle", triangle_seeds()), ("fuzz_wind_ekf", ekf_seeds()),
                           ("fuzz_spsa_wind_tracker", tracker_seeds()), ("fuzz_ulog", ulog_seeds())):
        d = os.path.join(HERE, "corpus", harness)
        os.makedirs(d, exist_ok=True)
        for name, e in sorted(seeds.items()):
            with open(os.path.join(d, "seed-" + name), "wb") as f:
                f.write(bytes(e.b))
        print(harness, len(seeds), "seeds")


if __name__ == "__main__":
    main()
