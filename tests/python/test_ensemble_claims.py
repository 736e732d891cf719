"""scripts/ensemble_claims.py's rule for the ensemble, on every mix of three realizations' verdicts:
holds in all -> holds; holds in none and fails in one at least -> does not hold; else inconclusive."""
import itertools
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import ensemble_claims  # noqa: E402

V = ("holds", "does not hold", "inconclusive")
for verdicts in itertools.product(V, repeat=3):
    v, counts = ensemble_claims.ensemble_verdict(list(verdicts))
    h, n, i = (verdicts.count(x) for x in V)
    want = "holds" if h == 3 else "does not hold" if h == 0 and n > 0 else "inconclusive"
    assert v == want, (verdicts, v)
    assert counts == f"{h}/{n}/{i}", (verdicts, counts)
print("ensemble_claims.py: the rule on all 27 mixes of three verdicts")
