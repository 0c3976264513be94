"""Campbell diagram (shaftcheck.model.campbell): crossings, order referral, serialisation, figure.

Expected crossing speeds are the closed form n = 60 f / m [1/min] for an order-m line meeting a
natural frequency f (docs/validation.md V17: forced peaks at n = 60 f / order); the frequency of a
two-inertia line is sqrt(k (J1 + J2)/(J1 J2)) / (2 pi) (docs/validation.md V1).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shaftcheck.model.campbell import CampbellResult, Order, campbell, crossing_speed, default_orders
from shaftcheck.model.modes import modal_analysis
from shaftcheck.model.shaftline import Body, Joint, PrimeMoverModel, PropellerModel, ShaftLine, Spring

RPM = 2 * math.pi / 60


def line_of(bodies, springs, joints=(), harmonics=(), blades=4, prop_speed=100.0) -> ShaftLine:
    pm = PrimeMoverModel(
        "diesel", 0, 1e6, 100.0, ((0.0, 1e4),), "speed", 0.0, 0.0, harmonics=tuple(harmonics)
    )
    prop = PropellerModel(
        len(bodies) - 1, 2.0, 0.6, blades, 2.0, "open", "fixed", 0.55, 0.0, prop_speed, None, None
    )
    return ShaftLine("c", tuple(bodies), tuple(springs), tuple(joints), pm, prop)


def two_inertias() -> ShaftLine:
    return line_of([Body("a", 1000.0), Body("b", 500.0)], [Spring("k", "shaft", 0, 1, 10e6)])


def test_crossings_of_a_two_inertia_line_are_exact():
    line = two_inertias()
    f = math.sqrt(10e6 * 1500 / 5e5) / (2 * math.pi)  # 27.566445 Hz
    res = campbell(line, (0.0, 500 * RPM), operating_range=(200 * RPM, 450 * RPM))
    assert [o.order for o in res.orders] == [4.0, 8.0, 12.0]  # Z, 2Z, 3Z; no joint, no harmonic
    by_order = {c.order: c for c in res.crossings}
    assert sorted(by_order) == [4.0, 8.0, 12.0]
    for m, c in by_order.items():
        assert c.rpm == pytest.approx(60 * f / m, rel=1e-12)
        assert c.speed == pytest.approx(2 * math.pi * f / m, rel=1e-12)
        assert c.frequency_hz == pytest.approx(f, rel=1e-12)
        assert c.band_rpm == pytest.approx((0.8 * c.rpm, 1.2 * c.rpm), rel=1e-15)
        assert (c.mode, c.mode_kind, c.mode_name, c.mode_label) == (1, "torsional", "1", "k")
    # 413.5 rpm (Z) is inside 200-450 rpm; 206.7 (2Z) inside; 137.8 (3Z) below
    assert [by_order[m].in_operating_range for m in (4.0, 8.0, 12.0)] == [True, True, False]
    assert crossing_speed(f, 4.0) == pytest.approx(by_order[4.0].speed, rel=1e-15)
    # frequencies tabulated per speed, constant in the linear model
    assert res.frequencies_hz.shape == (201, 1)
    np.testing.assert_allclose(res.frequencies_hz[:, 0], f, rtol=1e-12)


def test_crossings_outside_the_range_are_not_listed():
    res = campbell(two_inertias(), (300 * RPM, 400 * RPM))
    assert res.crossings == []  # Z at 413.5, 2Z at 206.7, 3Z at 137.8 rpm


def test_orders_referred_through_a_gear():
    # engine -k1- yoke in x yoke out = pinion | gear 3 | wheel -k2- propeller: the joint sits on the engine
    # shaft, which turns 3 times faster than the propeller
    bodies = [
        Body("engine", 200.0),
        Body("yoke in", 2.0),
        Body("yoke out", 2.0, kind="cardan", source=1, joint=0),
        Body("wheel", 20.0, kind="gear", source=2, ratio=3.0),
        Body("propeller", 900.0),
    ]
    springs = [Spring("k1", "shaft", 0, 1, 5e6), Spring("k2", "shaft", 3, 4, 2e7)]
    joints = [Joint("UJ", 1, 2, beta0=0.1)]
    line = line_of(bodies, springs, joints, harmonics=[(6.0, 1e3, 0.0), (6.0, 5e2, 1.0), (1.5, 1e2, 0.0)])
    orders = {(o.source, o.own_order): o for o in default_orders(line)}
    # joint orders 2 and 4 of a shaft turning 3 times faster than the propeller: 6 and 12 per propeller rev
    assert orders[("joint", 2.0)].order == pytest.approx(6.0, rel=1e-15)
    assert orders[("joint", 4.0)].order == pytest.approx(12.0, rel=1e-15)
    assert orders[("joint", 2.0)].reference == "UJ"
    # prime-mover orders (duplicates merged): 6 and 1.5 per engine rev -> 18 and 4.5 per propeller rev
    assert orders[("prime_mover", 6.0)].order == pytest.approx(18.0, rel=1e-15)
    assert orders[("prime_mover", 1.5)].order == pytest.approx(4.5, rel=1e-15)
    assert sum(1 for o in default_orders(line) if o.source == "prime_mover") == 2
    res = campbell(line, (0.0, 300 * RPM))
    modal = modal_analysis(line)
    for c in res.crossings:
        (i,) = [i for i in modal.elastic if (modal.number[i], modal.kind[i]) == (c.mode, c.mode_kind)]
        f = modal.natural_frequencies_hz[i]
        assert c.rpm == pytest.approx(60 * f / c.order, rel=1e-12)


def test_user_orders_and_errors():
    res = campbell(two_inertias(), (0.0, 2000 * RPM), orders=[1.0, Order(2.5, "x", "user", 2.5, "propeller")])
    assert [c.order for c in res.crossings] == [2.5, 1.0]  # sorted by speed: 661.6 then 1654 rpm
    with pytest.raises(ValueError, match="order"):
        campbell(two_inertias(), (0.0, 100.0), orders=[-1.0])
    with pytest.raises(ValueError, match="speed_range"):
        campbell(two_inertias(), (100.0, 50.0))


def test_first_blade_order_resonance_window():
    line = two_inertias()
    f = math.sqrt(10e6 * 1500 / 5e5) / (2 * math.pi)
    n_z = 60 * f / 4  # 413.50 rpm
    # operating range ending at 380 rpm: the Z crossing is 8.8 % above it, inside the +-20 % window
    res = campbell(line, (0.0, 600 * RPM), operating_range=(200 * RPM, 380 * RPM))
    hits = res.first_blade_order_resonances()
    assert [c.order for c in hits] == [4.0] and not hits[0].in_operating_range
    assert hits[0].rpm == pytest.approx(n_z, rel=1e-12)
    # ending at 330 rpm: 413.5 > 1.2 * 330 = 396 rpm, no first blade order resonance in the window
    res = campbell(line, (0.0, 600 * RPM), operating_range=(200 * RPM, 330 * RPM))
    assert res.first_blade_order_resonances() == []
    assert res.select(source="blade", multiple=2)[0].rpm == pytest.approx(n_z / 2, rel=1e-12)
    np.testing.assert_allclose(res.crossing_speeds(), [2 * math.pi * f / 8])  # only 2Z is in 200-330 rpm


def test_campbell_json_roundtrip_and_plot():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    bodies = [
        Body("m", 100.0),
        Body("yi", 1.0),
        Body("yo", 1.0, kind="cardan", source=1, joint=0),
        Body("p", 300.0),
    ]
    springs = [Spring("k1", "shaft", 0, 1, 2e6), Spring("k2", "shaft", 2, 3, 3e6)]
    line = line_of(bodies, springs, [Joint("UJ", 1, 2, beta0=0.1)])
    res = campbell(line, (0.0, 900 * RPM), n_points=51, operating_range=(300 * RPM, 750 * RPM))
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    back = CampbellResult.from_dict(d)
    assert back.crossings == res.crossings and back.orders == res.orders
    np.testing.assert_array_equal(back.frequencies_hz, res.frequencies_hz)
    assert back.to_dict() == d
    fig = res.plot()
    ax = fig.get_axes()[0]
    assert "[1/min]" in ax.get_xlabel() and "[Hz]" in ax.get_ylabel()
    assert ax.get_xlim() == pytest.approx((0.0, 900.0))
    FigureCanvasAgg(fig).draw()


def test_mode_labels_sit_clear_of_their_crossing_markers():
    # the main example's tilt mode (8 Hz) has four crossings below 250 rpm; its label at the left end of
    # the line covered them. Each mode's label now sits in the widest stretch of its line without markers.
    from shaftcheck.model import build_model
    from shaftcheck.model.assemble import operating_speed_range
    from shaftcheck.resources import examples_dir
    from shaftcheck.spec import load_spec

    spec = load_spec(examples_dir() / "polar_tug.yaml")
    line = build_model(spec)
    op = operating_speed_range(spec, line)
    top = max(op[1], line.propeller.rated_speed, line.propeller.bollard_speed or 0.0)
    res = campbell(line, (0.0, 1.25 * top), operating_range=op)
    ax = res.plot().axes[0]
    lo, hi = ax.get_xlim()
    labels = {t.get_text(): t.xy[0] for t in ax.texts if "mode" in t.get_text() and "Hz" in t.get_text()}
    tilt = next(x for text, x in labels.items() if text.startswith("tilt mode"))
    marks = [c.rpm for c in res.crossings if c.mode_kind == "tilt"]
    assert len(marks) >= 3 and all(abs(tilt - m) > 0.1 * (hi - lo) for m in marks), (tilt, marks)
