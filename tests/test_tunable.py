"""Run-time gains declared by each controller (``ControllerType.tunable``): the declaration's
checks, the declarations of the listed controllers, and a plugin's tunable gains reaching the
firmware component without anything in ``src/`` naming them."""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import pytest

from ansmc.codegen.component import render_component
from ansmc.controllers import ControllerType, get, make_controller, names, positive_per_joint, register, unregister
from ansmc.controllers.tunable import SIGNS, gain_signs, gain_vector, tunable_fields, tunable_step
from ansmc.geometry import Geometry


@dataclass(frozen=True)
class Inner:
    kp: tuple = (1.0, 2.0, 3.0)
    k0: float = 0.5


@dataclass(frozen=True)
class PDGains:
    kp: tuple = (40.0, 40.0, 40.0)
    kd: tuple = (8.0, 8.0, 8.0)
    hold: float = 0.0
    inner: Inner = field(default_factory=Inner)
    flags: tuple = (True, False, True)

    def __post_init__(self) -> None:
        positive_per_joint(self, "kp", "kd")


def _pd_law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_times, C_times):
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    tau = M_times(ddtheta_d) + C_times(dtheta_d) + ca.vertcat(*gains.kp) * e + ca.vertcat(*gains.kd) * de
    return tau, ca.SX(0, 1), de + e, ca.SX.zeros(3, 1)


def _pd(**kwargs: object) -> ControllerType:
    return ControllerType(name="pd_test", label="PD", reference=None, color="k", gains=PDGains, law=_pd_law,
                          **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(("tunable", "message"), [
    ({"ki": "integral gain, 1/s^3"},
     re.escape("controller 'pd_test': tunable gain 'ki' is not a field of PDGains (fields: kp, kd, hold, inner, flags)")),
    ({"inner.kd": "gain, 1/s"}, re.escape("tunable gain 'inner.kd' is not a field of PDGains.inner (fields: kp, k0)")),
    ({"kp.x": "gain, 1/s"}, r"tunable gain 'kp.x' is not a field of PDGains.kp \(fields: none\)"),
    ({"hold": "hold, s"}, r"tunable gain 'hold' must be a per-joint triple of numbers \(one value per joint\), "
                          r"its default is 0.0"),
    ({"inner": "the inner gains"}, "tunable gain 'inner' must be a per-joint triple of numbers"),
    ({"flags": "flags"}, r"tunable gain 'flags' must be a per-joint triple of numbers .* \(True, False, True\)"),
    ({"kp": ""}, "tunable gain 'kp' needs its meaning and units, one line of text"),
    ({"kp": "a gain\nover two lines"}, "tunable gain 'kp' needs its meaning and units"),
    ({"kp": "ends the C comment */ here"}, "tunable gain 'kp' needs its meaning and units"),
    ({"kp": 3.0}, "tunable gain 'kp' needs its meaning and units"),
    ({"kp-1": "gain"}, "tunable gain 'kp-1' must be a dotted path of field names"),
    ({"kp": "Kp, 1/s^2", "inner.kp": "Kp, 1/s^2"},
     "tunable gains 'kp' and 'inner.kp' would both be the component's parameter 'kp'; declare one of them"),
    (("kp", "kd"), "controller 'pd_test': tunable must be a mapping of gain path -> meaning and units, got tuple"),
])
def test_a_bad_declaration_is_refused_naming_controller_and_path(tunable: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        _pd(tunable=tunable)


def test_a_declaration_is_read_only_ordered_and_keeps_the_type_hashable() -> None:
    pd = _pd(tunable={"kd": "Kd, 1/s", "inner.kp": "inner Kp, 1/s^2"})
    assert list(pd.tunable) == ["kd", "inner.kp"] and pd.tunable["kd"] == "Kd, 1/s"
    with pytest.raises(TypeError):
        pd.tunable["kp"] = "Kp"  # type: ignore[index]
    assert dict(_pd().tunable) == {} and hash(pd) == hash(dataclasses.replace(pd, tunable={}))
    assert pd == _pd(tunable={"kd": "Kd, 1/s", "inner.kp": "inner Kp, 1/s^2"}) and pd != _pd()


def test_listed_controllers_declare_their_triples() -> None:
    """The paper's three keep the fields (and order) of the component they had; the baselines
    take everything but computed_torque's hold at run time."""
    assert {name: tunable_fields(name) for name in names()} == {
        "smc": ("c", "kappa", "H"),
        "ansmc_pid": ("c", "beta", "H", "rbf.Phi", "adapt.gamma", "adapt.lam"),
        "ansmc_itsm": ("c", "beta", "H", "rbf.Phi", "adapt.gamma", "adapt.lam"),
        "computed_torque": ("kp", "kd", "viscous", "coulomb"),
        "super_twisting": ("c", "H", "k1", "k2"),
    }
    assert tunable_fields("ansmc_sigma") == ()  # registered by name only: no component
    for name in names():
        assert all(doc.count(",") >= 1 for doc in get(name).tunable.values()), name  # meaning, units
        assert set(gain_signs(name).values()) <= set(SIGNS)
    assert gain_signs("computed_torque") == {"kp": "positive", "kd": "positive", "viscous": "non-negative",
                                             "coulomb": "non-negative"}


def test_gain_signs_follow_the_gains_class() -> None:
    @dataclass(frozen=True)
    class Mixed:
        a: tuple = (1.0, 1.0, 1.0)   # positive
        b: tuple = (0.0, 0.0, 0.0)   # non-negative
        c: tuple = (-1.0, 0.0, 1.0)  # anything finite

        def __post_init__(self) -> None:
            if min(self.a) <= 0 or min(self.b) < 0:
                raise ValueError("Mixed: a > 0, b >= 0")

    kind = register(ControllerType(name="mixed_test", label="mixed", reference=None, color="k", gains=Mixed,
                                   law=_pd_law, tunable={"a": "a, 1", "b": "b, 1", "c": "c, 1"}))
    try:
        assert gain_signs(kind.name) == {"a": "positive", "b": "non-negative", "c": "finite"}
    finally:
        unregister(kind.name)


@pytest.fixture
def pd_plugin():
    kind = register(_pd(tunable={"kp": "proportional gain Kp, 1/s^2", "kd": "derivative gain Kd, 1/s"}))
    yield kind
    unregister(kind.name)


def test_a_plugins_tunable_gains_reach_the_component(pd_plugin: ControllerType) -> None:
    """Declared in the plugin only: its tunable step takes them, and its component's parameters
    hold them, documented as declared, with the rest (hold, the inner gains) compiled in."""
    other = PDGains(kp=(30.0, 40.0, 50.0), kd=(6.0, 8.0, 10.0))
    ctrl, tunable = make_controller("pd_test", other), tunable_step("pd_test")
    rng = np.random.default_rng(7)
    args = [rng.normal(size=ctrl.step.size_in(i)) for i in range(ctrl.step.n_in())]
    for a, b in zip(ctrl.step(*args), tunable(*args, gain_vector("pd_test", other))):
        np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-14, atol=1e-14)
    header = render_component(Geometry.table_i(), "pd_test", "double")["double/ansmc_ctrl_pd_test.h"]
    assert "    double kp[3]; /* proportional gain Kp, 1/s^2 */\n    double kd[3]; /* derivative gain Kd, 1/s */\n" in header
    assert "Compiled in:\n   hold = 0.0, flags = (True, False, True)." in header
