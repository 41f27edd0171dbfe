"""The seaway scenarios of the evaluation (issue: heading at sea with the
real pendulum), each varied one factor at a time around a base case, and
each replayed with and without the compensation.

With: the installation told on the receive line (ARM, PEND) and RMC at
1 Hz for the speed. Without: PEND,FN,0 and no ARM and no GNSS, so the
firmware takes the pendulum's reading as the tilt.
"""
import copy

# The base case: a swing to calibrate, a gentle run-up to the voyage's
# speed, then five minutes at sea. Scored from the window's start.
BASE = {
    "seed": 31, "duration_s": 360.0, "row_ms": 10,
    "calibration_swing_s": 60.0, "swing_rate_dps": 6.0, "swing_speed_mps": 2.0, "transition_s": 30.0,
    "heading0_deg": 40.0, "rate_schedule": [[0, 0]],
    "roll": [[10.0, 12.0, 0.0]], "pitch": [[5.0, 8.0, 60.0]],
    "heave_amp_m": 1.5, "heave_period_s": 8.0,
    "speed_mps": 7.0, "arm_m": [5.0, 0.0, 5.0],
    "pendulum": "dynamic", "pendulum_fn_hz": 1.2, "pendulum_zeta": 0.5,
    "pot_noise": 1.2, "sensor_noise": 2.0, "bearing_noise_deg": 0.1,
    "offset1": 120.0, "offset2": -80.0, "gain2": 1.1, "beta_deg": 2.0, "dip_deg": 53.0,
    "gnss": {"period_s": 1.0, "sentences": ["RMC"], "velocity_noise_mps": 0.03},
}
WINDOW_AFTER_SWING_S = 60.0

# The voyage: a 20 deg roll with turns, the sensor 12 m forward and 8 m up,
# scored from t = 100 s.
VOYAGE = {
    "seed": 5, "duration_s": 400.0, "row_ms": 10,
    "calibration_swing_s": 90.0, "swing_rate_dps": 4.0, "swing_speed_mps": 2.0, "heading0_deg": 40.0,
    "rate_schedule": [[0, 0], [20, 0], [30, 2], [100, 2], [110, -3], [200, -3], [210, 0], [310, 0]],
    "roll": [[20.0, 12.0, 0.0]], "pitch": [[5.0, 8.0, 60.0]], "heave_amp_m": 1.5, "heave_period_s": 8.0,
    "speed_mps": 7.0, "arm_m": [12.0, 0.0, 8.0], "pendulum": "dynamic", "pendulum_fn_hz": 1.2,
    "pendulum_zeta": 0.5, "pot_noise": 1.2, "sensor_noise": 2.0, "bearing_noise_deg": 0.1,
    "offset1": 120.0, "offset2": -80.0, "gain2": 1.1, "beta_deg": 2.0, "dip_deg": 53.0,
    "gnss": {"period_s": 1.0, "sentences": ["RMC"], "velocity_noise_mps": 0.03},
}
VOYAGE_SCORED_FROM_S = 100.0
# The generator passes from the swing to the voyage in 10 s (transition_s):
# 2 to 7 m/s and 0 to 20 deg of roll. Its surge, 0.9 m/s^2 at the peak,
# reads as 5 deg of pitch that nothing on board measures, and the
# narrow-band averages start on a growing roll; from here both have gone.
VOYAGE_SETTLED_FROM_S = 130.0


def _variant(name, what, **over):
    cfg = copy.deepcopy(BASE)
    cfg.update(over)
    return name, what, cfg


def scenarios():
    """[(name, what, cfg, window_start_s, compensated_too)]"""
    out = []
    start = BASE["calibration_swing_s"] + WINDOW_AFTER_SWING_S
    for amp in (5.0, 10.0, 20.0):
        for period in (8.0, 12.0, 16.0):
            name = f"roll{amp:.0f}_{period:.0f}s"
            out.append(_variant(name, f"roll {amp:.0f}° / {period:.0f} s" +
                                (" (base: pitch 5°/8 s, heave 1.5 m, 7 m/s, arm 5 m fwd 5 m up)"
                                 if (amp, period) == (10.0, 12.0) else ""),
                                roll=[[amp, period, 0.0]]))
    out += [
        _variant("heave_0", "no heave", heave_amp_m=0.0),
        _variant("speed_0", "stopped (0 m/s)", speed_mps=0.0),
        _variant("speed_12", "12 m/s", speed_mps=12.0),
        _variant("turn_plus3", "turning +3°/s", rate_schedule=[[0, 0], [30, 3.0]]),
        _variant("turn_minus3", "turning −3°/s", rate_schedule=[[0, 0], [30, -3.0]]),
        _variant("arm_0", "sensor at the centre of rotation", arm_m=[0.0, 0.0, 0.0]),
        _variant("arm_10", "arm 10 m forward, 10 m up", arm_m=[10.0, 0.0, 10.0]),
        _variant("irregular", "irregular: roll 12°/11 s + 5°/7.3 s, pitch 4°/8 s + 2°/5.1 s, yaw 2°/15 s",
                 roll=[[12.0, 11.0, 0.0], [5.0, 7.3, 40.0]], pitch=[[4.0, 8.0, 60.0], [2.0, 5.1, 10.0]],
                 yaw=[[2.0, 15.0, 0.0]]),
    ]
    rows = [(n, w, c, start, True) for n, w, c in out]
    rows.append(("voyage", "the voyage: roll 20°/12 s, turns +2/−3°/s, sensor 12 m forward and 8 m up",
                 copy.deepcopy(VOYAGE), VOYAGE_SCORED_FROM_S, True))
    # How the figures hang on the passage from the swing, which the hidden
    # check does not give: abrupt (speed and roll rate step), and a 3 s
    # passage whose surge (3 m/s^2) reads as 18 deg of pitch.
    for name, what, passage in (("voyage_abrupt", "the voyage, stepping from the swing (no passage)", 0.0),
                                ("voyage_passage_3s", "the voyage, a 3 s passage from the swing (surge 3 m/s²)",
                                 3.0)):
        cfg = copy.deepcopy(VOYAGE)
        cfg["transition_s"] = passage
        rows.append((name, what, cfg, VOYAGE_SCORED_FROM_S, True))
    # Where the settled voyage's error comes from: one cause taken away at a
    # time, scored once the passage has gone (the voyage itself from then is
    # in the targets' table).
    settled = f", from t = {VOYAGE_SETTLED_FROM_S:.0f} s"
    for name, what, over in (("voyage_no_heave", "the voyage without heave", {"heave_amp_m": 0.0}),
                             ("voyage_no_turns", "the voyage on a steady heading", {"rate_schedule": [[0, 0]]}),
                             ("voyage_no_heave_no_turns", "the voyage without heave, on a steady heading",
                              {"heave_amp_m": 0.0, "rate_schedule": [[0, 0]]})):
        cfg = copy.deepcopy(VOYAGE)
        cfg.update(over)
        rows.append((name, what + settled, cfg, VOYAGE_SETTLED_FROM_S, True))
    ideal = copy.deepcopy(VOYAGE)
    ideal.update(pendulum="ideal", gnss=None)
    rows.append(("voyage_ideal", "the same voyage, a pendulum that reads the true tilt", ideal,
                 VOYAGE_SCORED_FROM_S, False))
    return rows


def commands(cfg, compensated):
    """The receive line's commands (ship_motion rx_commands) for a replay."""
    cmds = [[0, "PKMZC,UNLOCK"]]
    if not compensated:
        return cmds + [[0, "PKMZC,SET,PEND,FN,0"]]
    arm = cfg.get("arm_m") or [0.0, 0.0, 0.0]
    for axis, v in zip("XYZ", arm):
        if v:
            cmds.append([0, f"PKMZC,SET,ARM,{axis},{v:.1f}"])
    cmds.append([0, f"PKMZC,SET,PEND,FN,{cfg['pendulum_fn_hz']:.2f}"])
    cmds.append([0, f"PKMZC,SET,PEND,ZETA,{cfg['pendulum_zeta']:.2f}"])
    return cmds


# Bounds: MSC.116(73) 4.3.2.3, and the project's own targets for the voyage.
MSC_DYNAMIC_DEG = 1.5
MSC_FAST_DEG = 0.5
VOYAGE_TARGET = (1.0, 0.5)        # max with the mean removed, fast
VOYAGE_IDEAL_TARGET = (0.6, 0.3)
