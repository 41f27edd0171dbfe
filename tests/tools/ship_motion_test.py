#!/usr/bin/env python3
"""The stream generator's physics against closed forms (ctest ShipMotion.*).

Each case sets up a motion whose answer is known on paper and checks what
tools/streams/ship_motion.py computes: the pendulum's target direction, its
dynamics, the body rates, the field. Stdlib only.
"""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "streams"))
import ship_motion as sm  # noqa: E402

G = sm.G


def scenario(**kw):
    return sm.Scenario(kw)


class SteadyTurn(unittest.TestCase):
    def test_apparent_roll_is_atan_of_speed_times_rate_over_g(self):
        for speed, rate in ((8.0, 3.0), (12.0, -2.0), (2.0, 4.0)):
            sc = scenario(speed_mps=speed, rate_schedule=[[0, rate]], pendulum="specific_force")
            m = sc.motion(20.0)
            pitch, roll = sc.pendulum_target(m)
            expected = -math.atan(speed * math.radians(rate) / G)  # swings outward: port down in a starboard turn
            self.assertAlmostEqual(roll, expected, places=12)
            self.assertAlmostEqual(pitch, 0.0, places=12)

    def test_dynamic_pendulum_settles_on_the_same_angle(self):
        sc = scenario(speed_mps=8.0, rate_schedule=[[0, 3.0]], pendulum="dynamic",
                      pendulum_fn_hz=1.2, pendulum_zeta=0.5, duration_s=20.0)
        readings = list(sc.pendulum_readings())
        _, _, pitch, roll = readings[-1]
        self.assertAlmostEqual(roll, math.degrees(-math.atan(8.0 * math.radians(3.0) / G)), places=6)
        self.assertAlmostEqual(pitch, 0.0, places=6)

    def test_calibration_swing_at_speed_reads_its_centripetal_roll(self):
        sc = scenario(calibration_swing_s=90.0, swing_rate_dps=4.0, swing_speed_mps=2.0,
                      pendulum="specific_force")
        _, roll = sc.pendulum_target(sc.motion(45.0))
        self.assertAlmostEqual(roll, -math.atan(2.0 * math.radians(4.0) / G), places=12)


class Heave(unittest.TestCase):
    def test_pure_heave_reads_no_tilt(self):
        sc = scenario(heave_amp_m=1.5, heave_period_s=7.0, pendulum="specific_force")
        for t in (0.3, 1.7, 2.9, 4.4):
            m = sc.motion(t)
            self.assertNotEqual(m.heave_acc, 0.0)
            pitch, roll = sc.pendulum_target(m)
            self.assertAlmostEqual(pitch, 0.0, places=12)
            self.assertAlmostEqual(roll, 0.0, places=12)

    def test_heave_along_the_earth_vertical_leaves_a_static_tilt_alone(self):
        sc = scenario(heave_amp_m=1.5, heave_period_s=7.0, roll0_deg=15.0, pitch0_deg=-8.0,
                      pendulum="specific_force")
        for t in (0.3, 1.7, 2.9):
            pitch, roll = sc.pendulum_target(sc.motion(t))
            self.assertAlmostEqual(math.degrees(roll), 15.0, places=9)
            self.assertAlmostEqual(math.degrees(pitch), -8.0, places=9)


class LeverArm(unittest.TestCase):
    def test_harmonic_roll_at_height_reads_the_exact_rigid_body_angle(self):
        # Pure roll phi(t) about x, sensor h above: a = (0, h phi'', h phi'^2),
        # so the pendulum reads atan2(g sin phi - h phi'', g cos phi - h phi'^2).
        h, amp, period = 8.0, 20.0, 12.0
        sc = scenario(roll=[[amp, period, 0.0]], arm_m=[0.0, 0.0, h], pendulum="specific_force")
        w = 2 * math.pi / period
        for t in (0.5, 2.0, 3.0, 7.1, 10.2):
            phi = math.radians(amp) * math.sin(w * t)
            d_phi = math.radians(amp) * w * math.cos(w * t)
            dd_phi = -w * w * phi
            expected = math.atan2(G * math.sin(phi) - h * dd_phi, G * math.cos(phi) - h * d_phi ** 2)
            _, roll = sc.pendulum_target(sc.motion(t))
            self.assertAlmostEqual(roll, expected, places=12)

    def test_small_harmonic_roll_at_height_is_amplified_by_one_plus_h_w2_over_g(self):
        h, amp, period = 8.0, 2.0, 12.0
        sc = scenario(roll=[[amp, period, 0.0]], arm_m=[0.0, 0.0, h], pendulum="specific_force")
        w = 2 * math.pi / period
        peak = max(abs(math.degrees(sc.pendulum_target(sc.motion(k * 0.01))[1])) for k in range(1200))
        self.assertAlmostEqual(peak / amp, 1 + h * w * w / G, delta=0.002)

    def test_a_forward_arm_in_pitch_leaves_a_static_roll_alone(self):
        # Pitching with the sensor x forward: w' x r and w x (w x r) lie in
        # the plane of gravity's body components, so the roll is unchanged.
        sc = scenario(pitch=[[5.0, 8.0, 0.0]], roll0_deg=10.0, arm_m=[12.0, 0.0, 0.0],
                      pendulum="specific_force")
        for t in (0.7, 2.2, 5.9):
            m = sc.motion(t)
            _, roll = sc.pendulum_target(m)
            self.assertAlmostEqual(math.degrees(roll), 10.0, places=9)
            a = sc.sensor_acceleration(m)
            self.assertGreater(abs(a[2]), 0.01)  # the arm does accelerate it

    def test_lever_arm_acceleration_is_w_dot_cross_r_plus_w_cross_w_cross_r(self):
        # Against the second derivative of the sensor's earth position,
        # R_nb(t) r, by finite differences.
        sc = scenario(roll=[[20.0, 12.0, 0.0]], pitch=[[5.0, 8.0, 30.0]], yaw=[[2.0, 15.0, 70.0]],
                      rate_schedule=[[0, 2.0], [40, -3.0]], arm_m=[12.0, 1.0, 8.0],
                      pendulum="specific_force")
        r = sc.arm
        eps = 1e-3
        for t in (3.0, 17.3, 33.9):
            pos = [sm.mat_t_vec(tuple(zip(*sm.r_nb(mm.psi, mm.theta, mm.phi))), r)
                   for mm in (sc.motion(t - eps), sc.motion(t), sc.motion(t + eps))]
            acc_n = tuple((pos[2][i] - 2 * pos[1][i] + pos[0][i]) / eps ** 2 for i in range(3))
            m = sc.motion(t)
            m.speed = 0.0  # the rotation's part only
            acc_b = sc.sensor_acceleration(m)
            expected_b = sm.mat_t_vec(sm.r_nb(m.psi, m.theta, m.phi), acc_n)
            for i in range(3):
                self.assertAlmostEqual(acc_b[i], expected_b[i], delta=2e-5)


class BodyRates(unittest.TestCase):
    def test_body_rates_match_the_rotation_matrix_derivative(self):
        # R' = R [w]x: w from finite differences of R_nb, against body_rates.
        sc = scenario(roll=[[20.0, 12.0, 0.0]], pitch=[[5.0, 8.0, 30.0]], rate_schedule=[[0, 3.0]])
        eps = 1e-5
        for t in (1.0, 4.2, 9.7):
            a, b = sc.motion(t - eps), sc.motion(t + eps)
            m = sc.motion(t)
            R = sm.r_nb(m.psi, m.theta, m.phi)
            Ra, Rb = sm.r_nb(a.psi, a.theta, a.phi), sm.r_nb(b.psi, b.theta, b.phi)
            dR = tuple(tuple((Rb[i][j] - Ra[i][j]) / (2 * eps) for j in range(3)) for i in range(3))
            W = sm.matmul(tuple(zip(*R)), dR)  # R' R' = [w]x
            w_fd = (W[2][1], W[0][2], W[1][0])
            w, dw = sm.body_rates(m.theta, m.phi, m.d_psi, m.d_theta, m.d_phi, m.dd_psi, m.dd_theta, m.dd_phi)
            for i in range(3):
                self.assertAlmostEqual(w[i], w_fd[i], places=7)
            wa, _ = sm.body_rates(a.theta, a.phi, a.d_psi, a.d_theta, a.d_phi, 0, 0, 0)
            wb, _ = sm.body_rates(b.theta, b.phi, b.d_psi, b.d_theta, b.d_phi, 0, 0, 0)
            for i in range(3):
                self.assertAlmostEqual(dw[i], (wb[i] - wa[i]) / (2 * eps), places=5)

    def test_body_rates_differ_from_euler_rates_when_rolled(self):
        # At 20 deg of roll a pitch rate shows up in the body's yaw rate.
        w, _ = sm.body_rates(0.0, math.radians(20.0), 0.0, 0.1, 0.0, 0, 0, 0)
        self.assertAlmostEqual(w[2], -0.1 * math.sin(math.radians(20.0)), places=12)


class PendulumDynamics(unittest.TestCase):
    def step_response(self, fn, zeta):
        # Level, then held at 5 deg of pitch: the pendulum swings onto it.
        sc = scenario(grid=[[0, 0, 0], [0, 5.0, 0]], grid_hold_s=1.0, duration_s=6.0, row_ms=1,
                      pendulum="dynamic", pendulum_fn_hz=fn, pendulum_zeta=zeta)
        return [(t - 1.0, p - 5.0) for t, _, p, _ in sc.pendulum_readings() if t >= 1.0]

    def test_step_response_has_the_damped_frequency_and_decay(self):
        for fn, zeta in ((1.2, 0.2), (1.5, 0.4), (0.8, 0.1)):
            e = self.step_response(fn, zeta)
            peaks = [e[i] for i in range(1, len(e) - 1)
                     if abs(e[i][1]) > abs(e[i - 1][1]) and abs(e[i][1]) >= abs(e[i + 1][1])]
            period = 2 * (peaks[1][0] - peaks[0][0])  # successive extremes are half a period apart
            wd = 2 * math.pi * fn * math.sqrt(1 - zeta * zeta)
            self.assertAlmostEqual(period, 2 * math.pi / wd, delta=0.004)
            decay = abs(peaks[1][1] / peaks[0][1])  # half a period: exp(-zeta wn pi / wd)
            self.assertAlmostEqual(decay, math.exp(-zeta * 2 * math.pi * fn * math.pi / wd), delta=0.003)
            self.assertAlmostEqual(e[0][1], -5.0, delta=1e-3)  # starts from level (one 1 ms row in)

    def test_a_release_from_rest_follows_the_free_decay(self):
        # Held 10 deg to starboard on a level, still ship, let go at 1 s:
        # x(t) = D exp(-s t) (cos wd t + (s / wd) sin wd t), s = zeta wn.
        for fn, zeta in ((1.2, 0.5), (1.5, 0.2)):
            sc = scenario(duration_s=4.0, row_ms=5, pendulum="dynamic", pendulum_fn_hz=fn,
                          pendulum_zeta=zeta, pendulum_release=[1.0, 0.0, 10.0])
            wn = 2 * math.pi * fn
            s, wd = zeta * wn, wn * math.sqrt(1 - zeta * zeta)
            for t, _, p, r in sc.pendulum_readings():
                tau = max(0.0, t - 1.0)
                free = 10.0 * math.exp(-s * tau) * (math.cos(wd * tau) + s / wd * math.sin(wd * tau))
                self.assertAlmostEqual(r, free, delta=2e-4, msg=f"fn {fn} zeta {zeta} t {t}")
                self.assertAlmostEqual(p, 0.0, delta=1e-9)

    def test_lag_at_roll_frequency_is_the_second_order_phase(self):
        fn, zeta, period = 1.2, 0.5, 12.0
        sc = scenario(roll=[[20.0, period, 0.0]], pendulum="dynamic", pendulum_fn_hz=fn,
                      pendulum_zeta=zeta, duration_s=60.0, row_ms=5)
        rows = [(t, r) for t, _, _, r in sc.pendulum_readings() if t > 36.0]
        up = [t for (t, r), (_, r2) in zip(rows, rows[1:]) if r <= 0 < r2]
        w, wn = 2 * math.pi / period, 2 * math.pi * fn
        lag = math.atan2(2 * zeta * w / wn, 1 - (w / wn) ** 2) / w
        self.assertAlmostEqual(up[0] - 36.0, lag, delta=0.006)  # the input crosses zero upward at 36 s


class Field(unittest.TestCase):
    def test_level_field_gives_the_magnetic_heading(self):
        sc = scenario(variation_deg=-7.5, sensor_noise=0.0)
        for heading in (10.0, 100.0, 222.1, 300.0):
            sc.c["heading0_deg"] = heading
            bx, by, bz = sc.body_field(sc.motion(1.0))
            self.assertAlmostEqual(math.degrees(math.atan2(-by, bx)) % 360.0, (heading + 7.5) % 360.0, places=9)
            self.assertAlmostEqual(bz, 1000.0 * math.tan(math.radians(53.0)), places=6)


class SwingToVoyage(unittest.TestCase):
    """The end of a swing: every state and its derivative continuous, and the
    derivatives the ones the states' own differences give."""

    def setUp(self):
        self.sc = scenario(calibration_swing_s=90.0, swing_rate_dps=4.0, swing_speed_mps=2.0,
                           speed_mps=7.0, rate_schedule=[[0, 0], [20, 2]], heading0_deg=40.0,
                           roll=[[20.0, 12.0, 90.0]], pitch=[[5.0, 8.0, 60.0]], roll0_deg=2.0)

    def state(self, t):
        m = self.sc.motion(t)
        return m.psi, m.d_psi, m.theta, m.d_theta, m.phi, m.d_phi, m.speed

    def test_the_states_are_continuous_at_the_swing_end(self):
        before, after = self.state(90.0 - 1e-6), self.state(90.0 + 1e-6)
        for a, b in zip(before, after):
            self.assertAlmostEqual(a, b, places=5)

    def test_the_rates_are_the_derivatives_of_the_states(self):
        h = 1e-4
        for t in (90.5, 93.0, 95.0, 99.9, 104.0):
            lo, mid, hi = self.sc.motion(t - h), self.sc.motion(t), self.sc.motion(t + h)
            for x, dx, ddx in (("psi", "d_psi", "dd_psi"), ("theta", "d_theta", "dd_theta"),
                               ("phi", "d_phi", "dd_phi")):
                self.assertAlmostEqual((getattr(hi, x) - getattr(lo, x)) / (2 * h), getattr(mid, dx), places=6)
                self.assertAlmostEqual((getattr(hi, dx) - getattr(lo, dx)) / (2 * h), getattr(mid, ddx), places=5)
            self.assertAlmostEqual((hi.speed - lo.speed) / (2 * h), mid.d_speed, places=6)

    def test_after_the_transition_the_voyage_is_as_specified(self):
        m = self.sc.motion(90.0 + 15.0)
        self.assertAlmostEqual(m.speed, 7.0, places=12)
        self.assertAlmostEqual(m.phi, math.radians(2.0 + 20.0 * math.sin(2 * math.pi * 15 / 12 + math.pi / 2)),
                               places=12)
        # The heading: the schedule's integral (0 to 1.5 deg/s over 15 s) and
        # half the transition at the swing's rate.
        expected = 40.0 + 0.5 * 15 * (2.0 * 15 / 20) + 4.0 * 10.0 / 2
        self.assertAlmostEqual(m.psi, math.radians(expected), places=9)


class ReceiveLine(unittest.TestCase):
    def test_rmc_carries_the_ground_velocity_and_variation(self):
        sc = scenario(speed_mps=5.0, heading0_deg=30.0, current_mps=[0.4, 0.0], variation_deg=-7.5,
                      duration_s=3.0, gnss={"period_s": 1.0, "sentences": ["RMC"]})
        lines = sc.rx_lines()
        self.assertEqual([t for t, _ in lines], [0, 1000, 2000])
        body, cs = lines[0][1][1:].split("*")
        self.assertEqual(int(cs, 16), sm.nmea_checksum(body))
        f = body.split(",")
        vn, ve = 5 * math.cos(math.radians(30)) + 0.4, 5 * math.sin(math.radians(30))
        self.assertAlmostEqual(float(f[7]), math.hypot(vn, ve) / 0.514444, delta=0.006)
        self.assertAlmostEqual(float(f[8]), math.degrees(math.atan2(ve, vn)), delta=0.06)
        self.assertEqual(f[10:14], ["7.5", "W", "A", "V"])


if __name__ == "__main__":
    unittest.main()
