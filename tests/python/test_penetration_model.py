"""scripts/penetration_model.py against its own equations: the segment's half-angle, Hertz's
overlap, and the scalings the model must have (alpha_ws ~ phi_A^(2/3) as n_A ~ phi_A and each
bead's K ~ F^(1/3) ~ phi_A^(-1/3); alpha_bed ~ omega^(1/2) as t_c ~ 1/omega; the rise's
exponential approach to the wall's temperature)."""
import math
import os
import sys
import tomllib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import penetration_model as pm  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
for f in (0.05, 0.13, 0.5, 0.8):
    e = pm.half_angle(f)
    assert abs((2 * e - math.sin(2 * e)) / (2 * math.pi) - f) < 1e-12, f
assert abs(pm.half_angle(0.5) - math.pi / 2) < 1e-12
d = pm.hertz_overlap(1e-3, 3e6, 1.5e-3)
assert abs(4 / 3 * 3e6 * math.sqrt(1.5e-3) * d ** 1.5 - 1e-3) < 1e-15
with open(os.path.join(ROOT, "cases", "mono.toml"), "rb") as fh:
    case = tomllib.load(fh)
a = pm.model(case, 6, 0.4, 1.0)
b = pm.model(case, 6, 0.6, 1.0)
assert abs(b["alpha_ws"] / a["alpha_ws"] - (0.6 / 0.4) ** (2 / 3)) < 1e-9
# The bed side: alpha_bed ~ sqrt(lambda_bed / t_c), lambda_bed ~ Z K_pp ~ Z (1/Z)^(1/3) = Z^(2/3).
z5, z7 = pm.model(case, 5, 0.55, 1.0), pm.model(case, 7, 0.55, 1.0)
assert abs(z7["alpha_bed"] / z5["alpha_bed"] - (7 / 5) ** (1 / 3)) < 1e-9
fast = dict(case, drum=dict(case["drum"], speed_rpm=4 * case["drum"]["speed_rpm"]))
assert abs(pm.model(fast, 6, 0.55, 1.0)["alpha_bed"] / pm.model(case, 6, 0.55, 1.0)["alpha_bed"] - 2.0) < 1e-9
assert abs(pm.model(fast, 6, 0.55, 1.0)["alpha_ws"] - pm.model(case, 6, 0.55, 1.0)["alpha_ws"]) < 1e-12
# The mono bed of the paper: 13 % fill, a wall element under the bed 5.7 s a revolution at 3 rpm.
m = pm.model(case, 6, 0.55, 1.0)
assert abs(m["fill"] - 0.130) < 0.001 and abs(m["t_c"] - 5.7) < 0.05
print("penetration_model.py: the half-angle, Hertz, and the model's scalings")
