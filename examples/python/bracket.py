# %% [markdown]
# # sectan from Python: a bracket, a stepper, the local models
# Notebook-style script (cells marked `# %%`, open it in Jupyter/VS Code as a notebook, or run it
# with `python examples/python/bracket.py`); python/tests/test_examples.py executes it.

# %%
import numpy as np

import sectan
from sectan import forcing

# The README's quickstart: R(y) = y^2, F(t) = t^2 + 1, y(0) = 4 on [0, 4].
sol = sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: t * t + 1, 0.0, 4.0, 4.0,
                   options=sectan.Options(width_tol=1e-3))
ts = np.linspace(0.0, 4.0, 3601)
lo, hi = sol.lower(ts), sol.upper(ts)
print(f"{sol.lower(0.5):.6f} {sol.upper(0.5):.6f}  max width {sol.max_width:.3g}")
assert np.all(lo <= hi) and sol.max_width <= 1e-3

# %% [markdown]
# ## A ship under engine orders, step by step (what a simulator does)

# %%
ship = sectan.PowerLaw(15625.0 / 1.0e7, 2.0)          # d / mass: R(y) per unit mass
orders = np.repeat([1.28e6, 0.8e6, 1.6e6], 600) / 1.0e7  # thrust per mass, one value per 1 s step
st = sectan.Stepper(ship, 5.0, sectan.Options(width_tol=1e-3))
r = st.run(1.0, orders)                               # (1800, 2): lower, upper after each step
print(f"after {st.time:.0f} s: {r[-1, 0]:.4f} <= y <= {r[-1, 1]:.4f} m/s")

# %% [markdown]
# ## The plot (matplotlib; skipped when it is not installed or there is no display)

# %%
try:
    import matplotlib

    matplotlib.use("Agg")  # remove this line in Jupyter
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
    a1.fill_between(ts, lo, hi, color="tab:blue", alpha=0.4, label="bracket")
    a1.plot(ts, sol.mid(ts), "k", lw=0.8, label="mid")
    a1.set(xlabel="t", ylabel="y", title="y' + y^2 = t^2 + 1, y(0) = 4")
    a1.legend()
    a2.plot(ts, sol.width(ts))
    a2.axhline(sol.max_width, ls="--", color="gray", label="certified max width")
    a2.set(xlabel="t", ylabel="upper - lower", title="width")
    a2.legend()
    fig.tight_layout()
    fig.savefig("bracket.png", dpi=80)

# %% [markdown]
# ## The partition's local linear models, and their Takagi-Sugeno blend

# %%
bands = sol.local_models()                            # per band: lo, hi, a, b, B, width, ...
print(f"{len(bands)} bands; the first: a = {bands[0]['a']:.4f}, b = {bands[0]['b']:.4f}, "
      f"B = {bands[0]['B']:.4f}, strip width {bands[0]['width']:.2e}")
fuzzy = sol.takagi_sugeno()
doc = fuzzy.to_json()                                 # JSON for controller design
print(doc[:120], "...")
