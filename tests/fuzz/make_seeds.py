#!/usr/bin/env python3
"""Writes the committed seed corpora of the wind-layer harnesses (fuzz_wind_triangle,
fuzz_wind_ekf, fuzz_spsa_wind_tracker) into tests/fuzz/corpus/<harness>/seed-<name>.

Deterministic: no randomness, the same bytes on every run. Each seed is a plausible flight
encoded in the byte format of fuzz_input.hpp's Input (a 16-bit fraction of the field's scale
behind a selector byte below 160), so that the fuzzer starts past the rejections: a filter
that initializes and fuses, a tracker whose window fills. Usage: tests/fuzz/make_seeds.py
"""
import math
import os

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


def main():
    for harness, seeds in (("fuzz_wind_triangle", triangle_seeds()), ("fuzz_wind_ekf", ekf_seeds()),
                           ("fuzz_spsa_wind_tracker", tracker_seeds())):
        d = os.path.join(HERE, "corpus", harness)
        os.makedirs(d, exist_ok=True)
        for name, e in sorted(seeds.items()):
            with open(os.path.join(d, "seed-" + name), "wb") as f:
                f.write(bytes(e.b))
        print(harness, len(seeds), "seeds")


if __name__ == "__main__":
    main()
