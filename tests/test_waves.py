"""PM spectrum and its realisations, against closed forms and numerical integrals."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize_scalar
from tests_support import yulong

from shipmc.environment.waves import (
    G,
    PiersonMoskowitz,
    SeaState,
    encounter_frequency,
    fk_box_yaw_moment_rao,
    pm_peak_frequency,
    pm_spectrum,
    realise,
)

YULONG = yulong()


@pytest.mark.parametrize("Hs", [1.0, 3.0, 6.0])
def test_pm_moment_and_peak(Hs):
    m0, _ = quad(pm_spectrum, 1e-3, np.inf, args=(Hs,), limit=200)
    A, B = 8.1e-3 * G**2, 3.11 / Hs**2
    assert m0 == pytest.approx(A / (4 * B), rel=1e-8)
    # the paper's B = 3.11/Hs^2 rounds 4 A / g^2 = 3.118: 4 sqrt(m0) = 1.0013 Hs
    assert 4 * np.sqrt(m0) == pytest.approx(Hs, rel=2e-3)
    peak = minimize_scalar(lambda w: -pm_spectrum(w, Hs), bounds=(0.1, 3), method="bounded", options={"xatol": 1e-8}).x
    assert pm_peak_frequency(Hs) == pytest.approx(peak, rel=1e-5)
    assert pm_peak_frequency(Hs) == pytest.approx(1.2559 / np.sqrt(Hs), rel=1e-4)


# the other heights in the full suite: 2 s each
@pytest.mark.parametrize(
    "Hs", [pytest.param(1.0, marks=pytest.mark.slow), 3.0, pytest.param(6.0, marks=pytest.mark.slow)]
)
@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_realisation_statistics(Hs):
    """Time-domain elevation of seeded realisations: 4 std = Hs within sampling error,
    and the periodogram peaks at the PM peak frequency."""
    sea = SeaState(PiersonMoskowitz(Hs), chi=np.pi / 2, n_components=200)  # beam seas: omega_e = omega
    real = realise(sea, 7.2, [np.random.default_rng([5, i]) for i in range(8)])
    t = np.arange(0, 4 * 3600, 0.5)
    eta = np.stack([real.elevation(tk) for tk in t])  # (T, N)
    hs_est = 4 * eta.std(axis=0)
    # 8 records of 4 h: the sampling error of the std is a few per cent each
    assert hs_est.mean() == pytest.approx(Hs, rel=0.03)
    assert np.all(np.abs(hs_est / Hs - 1) < 0.1)
    spec = np.mean(np.abs(np.fft.rfft(eta, axis=0)) ** 2, axis=1)
    freq = 2 * np.pi * np.fft.rfftfreq(len(t), 0.5)
    # smooth the periodogram over +-0.05 rad/s before taking its peak
    width = int(0.05 / freq[1])
    smooth = np.convolve(spec, np.ones(2 * width + 1), mode="same")
    assert freq[np.argmax(smooth)] == pytest.approx(pm_peak_frequency(Hs), rel=0.08)


def test_same_replicate_same_sea():
    sea = SeaState(PiersonMoskowitz(3.0), chi=0.3)
    a = realise(sea, 7.2, [np.random.default_rng([1, i, 0]) for i in range(5)])
    b = realise(sea, 7.2, [np.random.default_rng([1, i, 0]) for i in (3,)])
    np.testing.assert_array_equal(a.phi[3], b.phi[0])
    np.testing.assert_array_equal(a.omega[3], b.omega[0])


def test_calm_sea():
    real = realise(SeaState(PiersonMoskowitz(0.0), chi=0.0), 7.2, [np.random.default_rng(0)])
    assert real.elevation(10.0)[0] == 0.0


def test_encounter_frequency():
    w = 0.7
    assert encounter_frequency(w, 7.2, np.pi / 2) == pytest.approx(w)
    # head seas raise, following seas lower the frequency by w^2 U / g
    assert encounter_frequency(w, 7.2, np.pi) == pytest.approx(w + w * w * 7.2 / G)
    assert encounter_frequency(w, 7.2, 0.0) == pytest.approx(w - w * w * 7.2 / G)


@pytest.mark.parametrize("omega, chi", [(0.05, np.pi / 4), (0.7, np.pi / 4), (1.1, 2.0), (0.5, 0.3)])
def test_froude_krylov_against_numerical_pressure_integral(omega, chi):
    """Closed-form box yaw moment vs a direct quadrature of the pressure over the hull sides."""
    s = YULONG
    k = omega**2 / G
    kx, ky = k * np.cos(chi), k * np.sin(chi)
    depth = quad(lambda z: np.exp(k * z), -s.d, 0)[0]
    p = lambda x, y: 1025 * G * depth * np.cos(kx * x + ky * y)  # noqa: E731, unit amplitude
    sides = quad(lambda x: x * (p(x, -s.B / 2) - p(x, s.B / 2)), -s.L / 2, s.L / 2, limit=200)[0]
    ends = quad(lambda y: y * (p(s.L / 2, y) - p(-s.L / 2, y)), -s.B / 2, s.B / 2)[0]
    assert fk_box_yaw_moment_rao(omega, chi, s) == pytest.approx(sides + ends, rel=1e-6, abs=1e-3)


def test_froude_krylov_long_wave_limit():
    s, chi, omega = YULONG, 0.6, 0.02
    k = omega**2 / G
    limit = 1025 * G * s.d * s.B * s.L * (s.L**2 - s.B**2) * k**2 * np.sin(2 * chi) / 24
    assert fk_box_yaw_moment_rao(omega, chi, s) == pytest.approx(limit, rel=1e-3)


def test_yulong_yaw_inertia():
    # docs/model.md, Two seas: rigid plus added (Clarke) yaw inertia of about 2.67e10 kg m^2
    assert YULONG.yaw_inertia == pytest.approx(2.67e10, rel=0.01)


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_moments_and_peak(gamma):
    from shipmc.environment.waves import Jonswap

    S = Jonswap(Hs=4.0, Tp=10.0, gamma=gamma)
    m0 = quad(S, 1e-3, 2.0, limit=400, points=[2 * np.pi / 10])[0] + quad(S, 2.0, np.inf)[0]
    assert 4 * np.sqrt(m0) == pytest.approx(4.0, rel=0.015)
    peak = minimize_scalar(lambda w: -S(w), bounds=(0.3, 1.2), method="bounded", options={"xatol": 1e-9}).x
    assert peak == pytest.approx(2 * np.pi / 10, rel=1e-4)


def test_jonswap_with_gamma_one_is_pm():
    from shipmc.environment.waves import Jonswap

    w = np.linspace(0.2, 3, 50)
    np.testing.assert_allclose(Jonswap(3.0, gamma=1.0)(w), pm_spectrum(w, 3.0), rtol=3e-3)


def test_ittc_moments_and_peak():
    from shipmc.environment.waves import ITTC

    S = ITTC(Hs=5.0, T1=8.0)
    m0 = quad(S, 1e-3, np.inf, limit=400)[0]
    assert m0 == pytest.approx(173 * 25 / (4 * 691), rel=1e-8)
    assert 4 * np.sqrt(m0) == pytest.approx(5.0, rel=1e-3)
    peak = minimize_scalar(lambda w: -S(w), bounds=(0.2, 2), method="bounded", options={"xatol": 1e-9}).x
    assert S.peak_frequency == pytest.approx(peak, rel=1e-5)


@pytest.mark.parametrize("name", ["pm", "jonswap", "ittc"])
def test_every_spectrum_realises_its_variance(name):
    from tests_support import cfg_waves

    from shipmc.assembly import build

    c = cfg_waves(name)
    sea = build.make_sea(c.waves)
    real = realise(sea, 7.2, [np.random.default_rng([2, i]) for i in range(64)])
    m0 = np.sum(real.a**2, axis=1) / 2  # exact variance of each random-phase realisation
    wp = sea.omega_p
    ref = quad(sea.density, 0.5 * wp, 5 * wp, limit=400, points=[wp])[0]
    # jittered bins make the realised variance unbiased (per replicate it scatters: docs/model.md)
    assert m0.mean() == pytest.approx(ref, rel=0.01)


def test_jonswap_gamma_follows_the_dnv_rule():
    from shipmc.environment.waves import Jonswap, dnv_gamma

    assert dnv_gamma(4.0, 3.6 * 2) == 5.0 and dnv_gamma(4.0, 5.0 * 2) == 1.0
    assert dnv_gamma(4.0, 4.3 * 2) == pytest.approx(np.exp(5.75 - 1.15 * 4.3))
    assert Jonswap(4.0).gamma == 1.0  # the PM peak period: Tp / sqrt(Hs) = 5.0
    assert Jonswap(4.0, Tp=7.2).gamma == 5.0 and Jonswap(4.0, gamma=2.0).gamma == 2.0


def test_daidola_is_clipped_at_the_minimum_of_its_cubic():
    from shipmc.environment.waves import DAIDOLA_X_MAX, daidola_cn

    x = np.linspace(0, 6, 601)
    c = daidola_cn(x)
    assert np.all(np.diff(c[x >= DAIDOLA_X_MAX]) == 0)
    assert c.max() < 0.06 and c.min() == pytest.approx(daidola_cn(DAIDOLA_X_MAX))
