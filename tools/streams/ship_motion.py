#!/usr/bin/env python3
"""Writes a recorded stream of a ship's motion, with truth columns.

usage: ship_motion.py SCENARIO.json OUT.csv [--rx OUT_RX.csv]
       ship_motion.py --list-keys

The scenario is a JSON object; every key has a default (see DEFAULTS). The
stream is what the firmware's peripherals would see: the CMPS03-compatible
module's bearing word and two raw sensor signals, and the pendulum pot's ADC
counts, one row every row_ms, plus the truth. --rx also writes what arrives
on the compass's receive line (rows t_ms,line): the scenario's commands and
the GNSS's sentences, for compass-replay --rx.

Physics (double precision, stdlib only, independent of the firmware):
- Frames: earth NED (x north, y east, z down); body x bow, y starboard,
  z down. Attitude is ZYX Euler: true heading psi, pitch theta (bow up +),
  roll phi (starboard down +); R_nb = Rz(psi) Ry(theta) Rx(phi).
- Motion: a level calibration swing (a steady turn at a speed), then, after
  a smooth transition from the swing's speed and rate (transition_s), a
  turn-rate schedule, a seaway of roll, pitch and yaw sinusoids, static
  tilts, or a grid of held attitudes. Euler rates and accelerations are
  analytic; the body rates follow from them (body_rates below): they are
  not the Euler rates once the ship is rolled.
- The sensor sits at lever arm r from the centre of rotation (arm_m: x
  forward, y starboard, height above the roll axis; body z = -height). Its
  acceleration is a_cg + w' x r + w x (w x r): a_cg is the ship's turn,
  d/dt of the velocity through water (speed along the true heading, no
  leeway), and the heave along the earth vertical. A current adds a
  constant ground velocity and no acceleration.
- The pendulum hangs along g - a in the body frame. "ideal" reads the true
  pitch and roll; "specific_force" reads the direction of g - a at once;
  "dynamic" follows that direction through a second-order response per
  axis (natural frequency, damping), integrated by RK4; pendulum_release
  holds it deflected, at rest, and lets it go. The pot reads
  level + gain x angle + noise, rounded, clamped to 0..1023.
- Field: strength field_counts horizontal, dip; magnetic north lies at
  true bearing variation_deg, so the body field is
  Rx(phi)' Ry(theta)' Rz(psi - variation)' (H, 0, H tan dip).
- Sensors: soft iron on the horizontal pair, then s1 = o1 + g1 x,
  s2 = o2 + g2 (y cos beta + x sin beta), Gaussian noise, rounded.
- Module bearing: an uncompensated 2-axis compass, atan2(-by, bx).
- GNSS (gnss): RMC (and VTG, VHW if asked) every period from the ground
  velocity, with noise, the variation, the UTC of the fix; a fix is dated
  at the arrival of its '$'.
Deterministic for a given seed.
"""
import json
import math
import random
import sys

DEFAULTS = {
    "seed": 1,
    "duration_s": 60.0,
    "row_ms": 10,
    # Heading (true) when the voyage begins, and its turn-rate schedule
    # [[t_s, rate_dps], ...], linear between breakpoints.
    "heading0_deg": 0.0,
    "rate_schedule": [[0.0, 0.0]],
    # A level calibration swing first: this long, at this rate (default one
    # full turn) and speed through water.
    "calibration_swing_s": 0.0,
    "swing_rate_dps": None,
    "swing_speed_mps": 0.0,
    # After a swing, the seaway, the speed and the turn rate pass from the
    # swing's values to the voyage's over this long (a quintic blend, so
    # that attitude, rates and accelerations stay continuous).
    "transition_s": 10.0,
    # Seaway: [[amplitude_deg, period_s, phase_deg], ...] per axis, plus the
    # single-component shorthand of earlier scenarios.
    "roll": [], "pitch": [], "yaw": [],
    "roll_amp_deg": 0.0, "roll_period_s": 10.0,
    "pitch_amp_deg": 0.0, "pitch_period_s": 7.0, "pitch_phase_deg": 60.0,
    "pitch0_deg": 0.0, "roll0_deg": 0.0,
    # Stepped grid: each entry [heading, pitch, roll] held grid_hold_s.
    "grid": [],
    "grid_hold_s": 4.0,
    # Pitch profile [[t_s, pitch_deg], ...], linear between points (Fig. 10).
    "pitch_profile": [],
    # Speed through water, m/s, and the current [north, east], m/s.
    "speed_mps": 0.0,
    "current_mps": [0.0, 0.0],
    # The sensor's position: [forward, starboard, height above the roll axis], m.
    "arm_m": None,
    "height_above_roll_axis_m": 0.0,  # shorthand for arm_m [0, 0, h]
    "heave_amp_m": 0.0, "heave_period_s": 8.0, "heave_phase_deg": 0.0,
    # Field and sensors.
    "field_counts": 1000.0, "dip_deg": 53.0, "variation_deg": 0.0,
    "offset1": 0.0, "offset2": 0.0, "gain1": 1.0, "gain2": 1.0, "beta_deg": 0.0,
    "soft_iron": [[1.0, 0.0], [0.0, 1.0]],
    "sensor_noise": 1.0,
    "bearing_noise_deg": 0.1,
    # Pendulum: "ideal", "specific_force" or "dynamic".
    "pendulum": "ideal",
    "pendulum_fn_hz": 1.5, "pendulum_zeta": 0.4,
    # A technician's release test (dynamic pendulum): held at [pitch_deg,
    # roll_deg] from where it would hang, at rest, until t_s, then let go.
    "pendulum_release": None,
    "pot_level": 492.0, "pot_counts_per_deg": 11.0, "pot_noise": 0.0,
    # I2C outages: [[t0_s, t1_s], ...] after the swing.
    "outages": [],
    # The receive line (--rx): commands [[t_ms, "PKMZC,..."], ...] (the
    # checksum is added), and the GNSS, e.g. {"period_s": 1, "sentences":
    # ["RMC"], "velocity_noise_mps": 0.03, "rmc_version": "4.10",
    # "start_s": 0, "utc": "120000", "date": "141226"}.
    "rx_commands": [],
    "gnss": None,
}
G = 9.80665


def interp(points, t):
    if not points:
        return 0.0
    if t <= points[0][0]:
        return points[0][1]
    for (t0, v0), (t1, v1) in zip(points, points[1:]):
        if t < t1:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    return points[-1][1]


def interp_slope(points, t):
    for (t0, v0), (t1, v1) in zip(points, points[1:]):
        if t0 <= t < t1:
            return (v1 - v0) / (t1 - t0)
    return 0.0


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return ((1, 0, 0), (0, c, -s), (0, s, c))


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, 0, s), (0, 1, 0), (-s, 0, c))


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, -s, 0), (s, c, 0), (0, 0, 1))


def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def mat_t_vec(m, v):
    """m' v."""
    return tuple(sum(m[k][i] * v[k] for k in range(3)) for i in range(3))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(*vs):
    return tuple(sum(c) for c in zip(*vs))


def r_nb(psi, theta, phi):
    return matmul(matmul(rot_z(psi), rot_y(theta)), rot_x(phi))


def body_rates(theta, phi, d_psi, d_theta, d_phi, dd_psi, dd_theta, dd_phi):
    """Body angular velocity and acceleration (rad/s, rad/s^2) from ZYX Euler
    angles and their derivatives: w = (p, q, r) with
        p = phi' - psi' sin(theta)
        q = theta' cos(phi) + psi' sin(phi) cos(theta)
        r = -theta' sin(phi) + psi' cos(phi) cos(theta)
    and w' their time derivatives by the product rule."""
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    p = d_phi - d_psi * st
    q = d_theta * cp + d_psi * sp * ct
    r = -d_theta * sp + d_psi * cp * ct
    dp = dd_phi - dd_psi * st - d_psi * d_theta * ct
    dq = (dd_theta * cp - d_theta * d_phi * sp + dd_psi * sp * ct + d_psi * d_phi * cp * ct
          - d_psi * d_theta * sp * st)
    dr = (-dd_theta * sp - d_theta * d_phi * cp + dd_psi * cp * ct - d_psi * d_phi * sp * ct
          - d_psi * d_theta * cp * st)
    return (p, q, r), (dp, dq, dr)


def tilt_of(d):
    """Pitch and roll (rad) that a pendulum hanging along body vector d reads."""
    return math.atan2(-d[0], math.hypot(d[1], d[2])), math.atan2(d[1], d[2])


class Motion:
    """The ship's state at one instant; angles in radians, SI units."""
    __slots__ = ("psi", "theta", "phi", "d_psi", "d_theta", "d_phi", "dd_psi", "dd_theta",
                 "dd_phi", "speed", "d_speed", "heave_acc", "static")


class Scenario:
    def __init__(self, cfg):
        unknown = set(cfg) - set(DEFAULTS)
        if unknown:
            raise SystemExit(f"ship_motion: unknown keys {sorted(unknown)}")
        c = dict(DEFAULTS, **cfg)
        self.c = c
        self.roll = [list(x) for x in c["roll"]]
        self.pitch = [list(x) for x in c["pitch"]]
        self.yaw = [list(x) for x in c["yaw"]]
        if c["roll_amp_deg"]:
            self.roll.append([c["roll_amp_deg"], c["roll_period_s"], 0.0])
        if c["pitch_amp_deg"]:
            self.pitch.append([c["pitch_amp_deg"], c["pitch_period_s"], c["pitch_phase_deg"]])
        arm = c["arm_m"] if c["arm_m"] is not None else [0.0, 0.0, c["height_above_roll_axis_m"]]
        self.arm = (arm[0], arm[1], -arm[2])  # body frame: z down
        swing = c["calibration_swing_s"]
        self.swing_rate = (c["swing_rate_dps"] if c["swing_rate_dps"] is not None
                           else (360.0 / swing if swing > 0 else 0.0))

    # ---------------------------------------------------------------- motion

    @staticmethod
    def _harmonics(components, ts):
        """Sum of A sin(w t + phase) and its first two derivatives, radians."""
        v = dv = ddv = 0.0
        for amp, period, phase in components:
            w = 2 * math.pi / period
            a = math.radians(amp)
            x = w * ts + math.radians(phase)
            v += a * math.sin(x)
            dv += a * w * math.cos(x)
            ddv += -a * w * w * math.sin(x)
        return v, dv, ddv

    def _integrated_heading(self, ts):
        pts = self.c["rate_schedule"]
        total, prev_t, prev_r = 0.0, 0.0, interp(pts, 0.0)
        knots = [p[0] for p in pts if 0.0 < p[0] < ts] + [ts]
        for k in knots:
            r = interp(pts, k)
            total += (prev_r + r) / 2 * (k - prev_t)
            prev_t, prev_r = k, r
        return total

    def _blend(self, ts):
        """The voyage's share e(ts) in 0..1 after a swing, and e', e''."""
        T = self.c["transition_s"]
        if self.c["calibration_swing_s"] <= 0 or T <= 0 or ts >= T:
            return 1.0, 0.0, 0.0
        u = max(ts, 0.0) / T
        e = u ** 3 * (10 - 15 * u + 6 * u * u)
        de = 30 * u * u * (1 - u) ** 2 / T
        dde = 60 * u * (1 - u) * (1 - 2 * u) / (T * T)
        return e, de, dde

    def _blend_integral(self, ts):
        """The integral of 1 - e over [0, ts]."""
        T = self.c["transition_s"]
        if self.c["calibration_swing_s"] <= 0 or T <= 0:
            return 0.0
        u = min(max(ts, 0.0) / T, 1.0)
        return T * (u - (u ** 6 - 3 * u ** 5 + 2.5 * u ** 4))

    @staticmethod
    def _scaled(e, de, dde, v, dv, ddv):
        return e * v, de * v + e * dv, dde * v + 2 * de * dv + e * ddv

    def motion(self, t):
        c = self.c
        m = Motion()
        m.static = False
        m.heave_acc = 0.0
        m.d_speed = 0.0
        swing = c["calibration_swing_s"]
        h_amp = c["heave_amp_m"]
        if h_amp:
            w = 2 * math.pi / c["heave_period_s"]
            m.heave_acc = -h_amp * w * w * math.sin(w * t + math.radians(c["heave_phase_deg"]))
        if t < swing:  # level, turning at a steady rate
            rate = self.swing_rate
            m.psi = math.radians(c["heading0_deg"] - rate * (swing - t))
            m.theta = m.phi = 0.0
            m.d_psi, m.d_theta, m.d_phi = math.radians(rate), 0.0, 0.0
            m.dd_psi = m.dd_theta = m.dd_phi = 0.0
            m.speed = c["swing_speed_mps"]
            return m
        ts = t - swing
        e, de, dde = self._blend(ts)
        dv_swing = c["swing_speed_mps"] - c["speed_mps"]
        m.speed = c["speed_mps"] + dv_swing * (1 - e) if swing > 0 else c["speed_mps"]
        m.d_speed = -dv_swing * de if swing > 0 else 0.0
        if c["grid"]:
            i = min(int(ts / c["grid_hold_s"]), len(c["grid"]) - 1)
            h, p, r = c["grid"][i]
            m.psi, m.theta, m.phi = math.radians(h), math.radians(p), math.radians(r)
            m.d_psi = m.d_theta = m.d_phi = m.dd_psi = m.dd_theta = m.dd_phi = 0.0
            m.speed, m.d_speed = c["speed_mps"], 0.0
            m.static = True
            return m
        yaw, d_yaw, dd_yaw = self._scaled(e, de, dde, *self._harmonics(self.yaw, ts))
        roll0 = math.radians(c["roll0_deg"])
        pitch0 = math.radians(c["pitch0_deg"])
        roll, d_roll, dd_roll = self._scaled(e, de, dde, *self._harmonics(self.roll, ts))
        roll, d_roll, dd_roll = roll + e * roll0, d_roll + de * roll0, dd_roll + dde * roll0
        pitch, d_pitch, dd_pitch = self._scaled(e, de, dde, *self._harmonics(self.pitch, ts))
        pitch, d_pitch, dd_pitch = pitch + e * pitch0, d_pitch + de * pitch0, dd_pitch + dde * pitch0
        sched = c["rate_schedule"]
        # The turn rate: the schedule's, with the swing's rate blended out.
        dr = math.radians(self.swing_rate - interp(sched, 0.0)) if swing > 0 else 0.0
        m.psi = (math.radians(c["heading0_deg"] + self._integrated_heading(ts)) + yaw
                 + dr * self._blend_integral(ts))
        m.d_psi = math.radians(interp(sched, ts)) + d_yaw + dr * (1 - e)
        m.dd_psi = math.radians(interp_slope(sched, ts)) + dd_yaw - dr * de
        prof = c["pitch_profile"]
        m.theta = math.radians(interp(prof, ts)) + pitch
        m.d_theta = math.radians(interp_slope(prof, ts)) + d_pitch
        m.dd_theta = dd_pitch
        m.phi = roll
        m.d_phi = d_roll
        m.dd_phi = dd_roll
        return m

    # --------------------------------------------------------------- physics

    def sensor_acceleration(self, m):
        """The sensor's acceleration in the body frame, m/s^2."""
        R = r_nb(m.psi, m.theta, m.phi)
        sp, cp = math.sin(m.psi), math.cos(m.psi)
        # Velocity through water v (cos psi, sin psi, 0); its derivative.
        a_cg = (m.d_speed * cp - m.speed * m.d_psi * sp,
                m.d_speed * sp + m.speed * m.d_psi * cp,
                m.heave_acc)
        w, dw = body_rates(m.theta, m.phi, m.d_psi, m.d_theta, m.d_phi,
                           m.dd_psi, m.dd_theta, m.dd_phi)
        r = self.arm
        return add(mat_t_vec(R, a_cg), cross(dw, r), cross(w, cross(w, r)))

    def gravity_body(self, m):
        return mat_t_vec(r_nb(m.psi, m.theta, m.phi), (0.0, 0.0, G))

    def pendulum_target(self, m):
        """Pitch and roll (rad) of g - a in the body frame."""
        g = self.gravity_body(m)
        a = self.sensor_acceleration(m)
        return tilt_of((g[0] - a[0], g[1] - a[1], g[2] - a[2]))

    def body_field(self, m):
        c = self.c
        h = c["field_counts"]
        z = h * math.tan(math.radians(c["dip_deg"]))
        return mat_t_vec(r_nb(m.psi - math.radians(c["variation_deg"]), m.theta, m.phi), (h, 0.0, z))

    def ground_velocity(self, m):
        cur = self.c["current_mps"]
        return (m.speed * math.cos(m.psi) + cur[0], m.speed * math.sin(m.psi) + cur[1])

    # --------------------------------------------------------------- streams

    def pendulum_readings(self):
        """Yields (t, motion, pitch_deg, roll_deg) for every row."""
        c = self.c
        dt = c["row_ms"] / 1000.0
        n = int(round(c["duration_s"] * 1000 / c["row_ms"]))
        kind = c["pendulum"]
        if kind not in ("ideal", "specific_force", "dynamic"):
            raise SystemExit(f"ship_motion: unknown pendulum '{kind}'")
        wn = 2 * math.pi * c["pendulum_fn_hz"]
        z = c["pendulum_zeta"]
        state = None
        prev_target = None
        release = c["pendulum_release"]
        if release is not None and kind != "dynamic":
            raise SystemExit("ship_motion: pendulum_release needs the dynamic pendulum")

        def deriv(s, u):
            # s = (pitch, pitch', roll, roll'); u = (pitch target, roll target)
            return (s[1], -2 * z * wn * s[1] - wn * wn * (s[0] - u[0]),
                    s[3], -2 * z * wn * s[3] - wn * wn * (s[2] - u[1]))

        for i in range(n + 1):
            t = i * dt
            m = self.motion(t)
            if kind == "ideal":
                yield t, m, math.degrees(m.theta), math.degrees(m.phi)
                continue
            target = self.pendulum_target(m)
            if kind == "specific_force":
                yield t, m, math.degrees(target[0]), math.degrees(target[1])
                continue
            if release is not None and t <= release[0]:
                # Held: deflected from the target, at rest; released from here.
                state = (target[0] + math.radians(release[1]), 0.0, target[1] + math.radians(release[2]), 0.0)
            elif state is None:
                state = (target[0], 0.0, target[1], 0.0)
            else:
                # RK4 over the row, the target linear between rows; a grid's
                # step is a step.
                steps = 4
                h = dt / steps
                u0 = target if m.static else prev_target
                for k in range(steps):
                    f0, f1 = k / steps, (k + 0.5) / steps
                    f2 = (k + 1) / steps
                    ua = tuple(u0[j] + (target[j] - u0[j]) * f0 for j in range(2))
                    ub = tuple(u0[j] + (target[j] - u0[j]) * f1 for j in range(2))
                    uc = tuple(u0[j] + (target[j] - u0[j]) * f2 for j in range(2))
                    k1 = deriv(state, ua)
                    k2 = deriv(tuple(s + h / 2 * d for s, d in zip(state, k1)), ub)
                    k3 = deriv(tuple(s + h / 2 * d for s, d in zip(state, k2)), ub)
                    k4 = deriv(tuple(s + h * d for s, d in zip(state, k3)), uc)
                    state = tuple(s + h / 6 * (a + 2 * b + 2 * cc + d)
                                  for s, a, b, cc, d in zip(state, k1, k2, k3, k4))
            prev_target = target
            yield t, m, math.degrees(state[0]), math.degrees(state[2])

    def rows(self):
        c = self.c
        rng = random.Random(c["seed"])
        si = c["soft_iron"]
        beta = math.radians(c["beta_deg"])
        swing = c["calibration_swing_s"]
        var = c["variation_deg"]
        for t, m, pp, pr in self.pendulum_readings():
            bx, by, _ = self.body_field(m)
            sx = si[0][0] * bx + si[0][1] * by
            sy = si[1][0] * bx + si[1][1] * by
            s1 = c["offset1"] + c["gain1"] * sx + rng.gauss(0, c["sensor_noise"])
            s2 = (c["offset2"] + c["gain2"] * (sy * math.cos(beta) + sx * math.sin(beta)) +
                  rng.gauss(0, c["sensor_noise"]))
            bearing = (math.degrees(math.atan2(-by, bx)) + rng.gauss(0, c["bearing_noise_deg"])) % 360.0

            def pot(a):
                v = c["pot_level"] + c["pot_counts_per_deg"] * a + rng.gauss(0, c["pot_noise"])
                return min(1023, max(0, round(v)))
            silent = any(a <= t - swing < b for a, b in c["outages"])
            cells = ["", "", ""] if silent else [
                str(round(bearing * 10) % 3600),
                str(max(-32768, min(32767, round(s1)))),
                str(max(-32768, min(32767, round(s2))))]
            true_north = math.degrees(m.psi) % 360.0
            magnetic = (true_north - var) % 360.0
            yield (f"{round(t * 1000)},{cells[0]},{cells[1]},{cells[2]},{pot(pp)},{pot(pr)},"
                   f"{magnetic:.3f},{math.degrees(m.theta):.3f},{math.degrees(m.phi):.3f},"
                   f"{true_north:.3f}")

    # ------------------------------------------------------------ receive line

    def rx_lines(self):
        """(t_ms, line) for the receive line: commands and GNSS sentences."""
        c = self.c
        out = [(int(t), nmea_sentence(body)) for t, body in c["rx_commands"]]
        g = c["gnss"]
        if g:
            rng = random.Random(c["seed"] + 7)
            period = g.get("period_s", 1.0)
            sentences = g.get("sentences", ["RMC"])
            noise = g.get("velocity_noise_mps", 0.0)
            version = g.get("rmc_version", "4.10")
            utc0 = g.get("utc", "120000")
            utc0_s = int(utc0[0:2]) * 3600 + int(utc0[2:4]) * 60 + int(utc0[4:6])
            date = g.get("date", "141226")
            lat, lon = 54.3, 10.15
            t = g.get("start_s", 0.0)
            end = c["duration_s"]
            while t < end - 1e-9:
                m = self.motion(t)
                vn, ve = self.ground_velocity(m)
                vn += rng.gauss(0, noise)
                ve += rng.gauss(0, noise)
                sog_kn = math.hypot(vn, ve) / 0.514444
                cog = math.degrees(math.atan2(ve, vn)) % 360.0
                u = utc0_s + t
                hh, mm, ss = int(u // 3600) % 24, int(u // 60) % 60, u % 60
                stamp = f"{hh:02d}{mm:02d}{ss:05.2f}"
                lat_s = f"{int(lat):02d}{(lat % 1) * 60:07.4f}"
                lon_s = f"{int(lon):03d}{(lon % 1) * 60:07.4f}"
                var = c["variation_deg"]
                var_s = f"{abs(var):.1f},{'E' if var >= 0 else 'W'}"
                ms = round(t * 1000)
                for s in sentences:
                    if s == "RMC":
                        body = (f"GPRMC,{stamp},A,{lat_s},N,{lon_s},E,{sog_kn:.2f},{cog:.1f},"
                                f"{date},{var_s},A")
                        if version == "4.10":
                            body += ",V"
                    elif s == "VTG":
                        body = f"GPVTG,{cog:.1f},T,{(cog - var) % 360:.1f},M,{sog_kn:.2f},N,{sog_kn * 1.852:.2f},K,A"
                    elif s == "VHW":
                        stw = m.speed / 0.514444
                        hdg = math.degrees(m.psi) % 360.0
                        body = f"VWVHW,{hdg:.1f},T,{(hdg - var) % 360:.1f},M,{stw:.2f},N,{stw * 1.852:.2f},K"
                    else:
                        raise SystemExit(f"ship_motion: unknown GNSS sentence {s}")
                    out.append((ms, nmea_sentence(body)))
                lat += vn * period / 111320.0
                lon += ve * period / (111320.0 * math.cos(math.radians(lat)))
                t += period
        out.sort(key=lambda x: x[0])  # stable: equal times keep their order
        return out


def nmea_checksum(body):
    x = 0
    for ch in body:
        x ^= ord(ch)
    return x


def nmea_sentence(body):
    """$body*hh: a sentence as it goes on the line, without CR LF."""
    return f"${body}*{nmea_checksum(body):02X}"


HEADER = ("t_ms,cmps_bearing,cmps_s1,cmps_s2,pot_x,pot_y,true_heading,true_pitch,true_roll,"
          "true_north_heading")


def main(argv):
    if len(argv) == 2 and argv[1] == "--list-keys":
        print(json.dumps(DEFAULTS, indent=1))
        return 0
    args = argv[1:]
    rx_path = None
    if "--rx" in args:
        i = args.index("--rx")
        if i + 1 >= len(args):
            sys.stderr.write("ship_motion: --rx takes a file\n")
            return 2
        rx_path = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        sys.stderr.write(__doc__.split("\n\n")[1] + "\n")
        return 2
    with open(args[0]) as f:
        cfg = json.load(f)
    sc = Scenario(cfg)
    with open(args[1], "w", newline="\n") as out:
        out.write(HEADER + "\n")
        for row in sc.rows():
            out.write(row + "\n")
    if rx_path:
        with open(rx_path, "w", newline="\n") as out:
            out.write("t_ms,line\n")
            for t, line in sc.rx_lines():
                out.write(f"{t},{line}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
