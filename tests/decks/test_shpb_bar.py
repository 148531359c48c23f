"""fix shpb/bar in LAMMPS: wave arrival and amplitude at the gauges, reflection from a free and
a rigid end, bar energy, the fast-forward, P1/P2 equilibrium of an elastic specimen, MPI ranks
and restarts, Pochhammer-Chree dispersion, bad input (issue 3)."""

import shutil

import numpy as np
import pytest

from lmprun import run, run_ok

E_BAR, RHO_BAR, D_BAR, L_BAR = 190e9, 7850.0, 0.019, 1.2
C0 = np.sqrt(E_BAR / RHO_BAR)
AREA = np.pi * D_BAR**2 / 4
DX = 5e-4
DT = 0.2 * DX / np.sqrt(500e9 / 4750)

SPECIMEN = f"""
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc {DX}
region          disc cylinder z 0 0 0.005 0 0.005 units box
create_box      1 disc
create_atoms    1 region disc
set             group all density 4750
set             group all volume {DX**3!r}
pair_style      peri/pmb/rate rate constant 13.48
pair_coeff      * * youngs 500e9 horizon {3.0001 * DX!r} gc {{gc}}
neighbor        {0.3 * DX!r} bin
fix             nve all nve
fix             PD all peri/dg
timestep        {DT!r}
"""


def read_gauges(path):
    """Columns of a fix shpb/bar gauge file, plus its clock offset and bar grid length."""
    lines = open(path).read().splitlines()
    header = [l for l in lines if not l.startswith("#")][0].strip().split(",")
    data = np.loadtxt(path, delimiter=",", comments="#", skiprows=len(
        [l for l in lines if l.startswith("#")]) + 1)
    cols = {name: data[:, k] for k, name in enumerate(header)}
    clock = [l for l in lines if "bar clock" in l][0]
    cols["offset"] = float(clock.split("LAMMPS time + ")[1].split()[0])
    cols["length"] = float(clock.split("bar grid length ")[1].split()[0])
    start = [l for l in lines if "pulse start" in l][0]
    cols["pulse_start"] = float(start.split(":")[1].split()[0])
    return cols


def bar_deck(gc="constant 1e12", incident="", transmitted="", extra="", nsteps=2000,
             thermo="f_inc[2] f_tra[2] f_inc[5] f_tra[5]"):
    return SPECIMEN.format(gc=gc) + f"""
fix             inc all shpb/bar incident y {incident} output inc.csv
fix             tra all shpb/bar transmitted y {transmitted} output tra.csv
{extra}
thermo_style    custom step time {thermo}
thermo_modify   format float %.15g
thermo          50
run             {nsteps}
"""


def test_free_end_reflection_and_bar_energy(tmp_path):
    """Face 5 mm short of the specimen: the bar end is free. The pulse reaches the mid-bar
    gauge at (L - a)/c0 with amplitude sigma/E, and comes back inverted (tension) 2a/c0
    later; the bar's energy is constant once the pulse is in."""
    amp, dur = 80e6, 20e-6
    res = run_ok(bar_deck(incident=f"pulse halfsine {amp} {dur} face -0.010",
                          nsteps=int(1.2 * dur / DT)), tmp_path)
    g = read_gauges(tmp_path / "inc.csv")
    t, eps, toward, away = g["time_s"], g["gauge1_strain"], g["gauge1_toward_specimen"], \
        g["gauge1_away_from_specimen"]
    a = 0.6
    dt_bar = t[1] - t[0]
    length = g["length"]    # the bar grid has whole cells: within half a cell of 1.2 m
    assert abs(length - L_BAR) <= 0.5 * C0 * dt_bar * (1 + 1e-9)
    arrival = t[np.argmax(np.abs(eps) > 0)]
    assert abs(arrival - (length - a) / C0) <= dt_bar
    # exact characteristics: the pulse reaches the gauge unchanged
    expected = -amp / E_BAR * np.sin(np.pi * np.clip(t - (length - a) / C0, 0, dur) / dur)
    inc_window = t < (length - a) / C0 + dur - dt_bar
    assert np.max(np.abs(toward - expected)[inc_window]) <= 1e-6 * amp / E_BAR
    # reflected wave: the incident one inverted, 2a/c0 later (2a/c0 is not a whole number of
    # steps: interpolate, which is exact to (pi dt/T)^2/8 ~ 3e-7 of the amplitude away from
    # steps, and the half-sine has slope kinks at its ends, where linear interpolation is off
    # by up to slope*dt/4: those two samples are left out)
    reflected = -np.interp(t - 2 * a / C0, t, toward, left=0.0)
    t_back = (length - a) / C0 + 2 * a / C0
    near_kink = (np.abs(t - t_back) <= dt_bar) | (np.abs(t - t_back - dur) <= dt_bar)
    assert np.max(np.abs(away - reflected)[~near_kink]) <= 1e-6 * amp / E_BAR
    assert away.max() == pytest.approx(amp / E_BAR, rel=1e-3)
    th = res.thermo()
    energy = th["f_inc[5]"]
    in_bar = th["Time"] + g["offset"] > dur
    assert np.ptp(energy[in_bar]) <= 1e-8 * energy[in_bar].max()
    # the energy a stress pulse carries (half strain, half kinetic): A/(rho c0) int sigma^2 dt
    assert energy[-1] == pytest.approx(AREA / (RHO_BAR * C0) * amp**2 * dur / 2, rel=1e-3)
    # no contact on either side: the free face never reaches the disc, and the transmitted
    # face only feels the disc's rest state, whose bonds carry round-off forces (the bond loop
    # takes 1/r from a reciprocal square root: a stretch of ~1e-16 at rest), 1e-12 of the pulse
    assert np.all(th["f_inc[2]"] == 0)
    assert np.max(np.abs(th["f_tra[2]"])) <= 1e-12 * amp * AREA


def test_rigid_specimen_reflects_the_incident_wave(tmp_path):
    """A specimen that cannot move, behind a stiff contact: the end force is twice the incident
    force and the reflected wave equals the incident one."""
    amp, dur = 50e6, 20e-6
    extra = "fix hold all setforce 0 0 0\nvelocity all set 0 0 0"
    run_ok(bar_deck(incident=f"pulse halfsine {amp} {dur} stiffness 1e22", extra=extra,
                    nsteps=int(1.3 * dur / DT), thermo="f_inc[2]"), tmp_path)
    g = read_gauges(tmp_path / "inc.csv")
    toward, away = g["gauge1_toward_specimen"], g["gauge1_away_from_specimen"]
    i0, j0 = np.argmax(np.abs(toward) > 0), np.argmax(np.abs(away) > 0)
    n = min(len(toward) - j0, int(dur / (g["time_s"][1] - g["time_s"][0])))
    err = np.max(np.abs(away[j0:j0 + n] - toward[i0:i0 + n])) / (amp / E_BAR)
    print(f"rigid end: max |reflected - incident| = {err:.2e} of the amplitude")
    assert err < 0.02


def test_elastic_specimen_reaches_equilibrium(tmp_path):
    """An unbreakable disc loaded by a slowly rising pulse: P1/P2 within 5% of 1 once the
    specimen has seen three transit times of its elastic wave."""
    rise, plateau = 15e-6, 15e-6
    res = run_ok(bar_deck(incident=f"pulse trapezoid 40e6 {rise} {plateau} 15e-6",
                          nsteps=int((rise + plateau) / DT)), tmp_path)
    th = res.thermo()
    t, p1, p2 = th["Time"], th["f_inc[2]"], th["f_tra[2]"]
    transit = 0.010 / np.sqrt(500e9 / 4750)
    loaded = t[np.argmax(p1 > 0)]
    # on the plateau of the load, once three transit times have passed
    late = (t > loaded + rise + 3 * transit) & (t < loaded + rise + plateau)
    assert late.sum() > 10
    ratio = p1[late] / p2[late]
    print(f"P1/P2 after three transits: {ratio.min():.4f} .. {ratio.max():.4f}")
    assert np.all(np.abs(ratio - 1) < 0.05)


@pytest.mark.parametrize("gc", ["linear 27.13 43.80", "constant 1e12"])
def test_ranks_and_restart_give_the_same_gauges(tmp_path, gc):
    """-np 2 gives the gauges of -np 1 (a breaking and an elastic disc); a restart half-way
    continues them (elastic disc: with fracture, the different atom order after read_restart
    changes round-off, which cracks amplify)."""
    deck = bar_deck(gc=gc, incident="pulse halfsine 150e6 40e-6", nsteps=1200)
    run_ok(deck, tmp_path / "np1")
    run_ok(deck, tmp_path / "np2", np=2)
    for name in ("inc.csv", "tra.csv"):
        a, b = read_gauges(tmp_path / "np1" / name), read_gauges(tmp_path / "np2" / name)
        scale = np.max(np.abs(a["gauge1_strain"]))
        assert scale > 0
        assert np.max(np.abs(a["gauge1_strain"] - b["gauge1_strain"])) <= 1e-10 * scale
    if gc != "constant 1e12":
        return

    # restart half-way: the bar state, gauge histories and clock continue
    half = deck.replace("run             1200", "run             600\nwrite_restart   half.restart")
    run_ok(half, tmp_path / "first")
    (tmp_path / "second").mkdir()
    shutil.copy(tmp_path / "first" / "half.restart", tmp_path / "second")
    second = f"""
read_restart    half.restart
neighbor        {0.3 * DX!r} bin
fix             nve all nve
fix             PD all peri/dg
fix             inc all shpb/bar incident y pulse halfsine 150e6 40e-6 output inc.csv
fix             tra all shpb/bar transmitted y output tra.csv
thermo_style    custom step time f_inc[2] f_tra[2]
thermo          50
run             600
"""
    run_ok(second, tmp_path / "second")
    for name in ("inc.csv", "tra.csv"):
        a, b = read_gauges(tmp_path / "np1" / name), read_gauges(tmp_path / "second" / name)
        assert len(a["time_s"]) == len(b["time_s"])
        scale = np.max(np.abs(a["gauge1_strain"]))
        assert np.max(np.abs(a["gauge1_strain"] - b["gauge1_strain"])) <= 1e-9 * scale, name


def test_bar_definition_order_does_not_matter(tmp_path):
    """The transmitted bar may be defined first: the bars then still touch the disc at its
    outermost atoms, and the runs agree."""
    common = dict(gc="constant 1e12", nsteps=600)
    run_ok(bar_deck(incident="pulse halfsine 100e6 20e-6", **common), tmp_path / "usual")
    swapped = SPECIMEN.format(gc="constant 1e12") + """
fix             tra all shpb/bar transmitted y output tra.csv
fix             inc all shpb/bar incident y pulse halfsine 100e6 20e-6 output inc.csv
thermo_style    custom step time f_inc[2] f_tra[2] f_inc[7] f_tra[7]
thermo          50
run             600
"""
    run_ok(swapped, tmp_path / "swapped")
    for name in ("inc.csv", "tra.csv"):
        a = read_gauges(tmp_path / "usual" / name)
        b = read_gauges(tmp_path / "swapped" / name)
        assert np.allclose(a["gauge1_strain"], b["gauge1_strain"], rtol=0, atol=1e-12)


BAD = {
    "no atoms in front": ("pulse halfsine 1e8 1e-5 face 0.02", "no specimen atoms in front"),
    "gauge outside": ("pulse halfsine 1e8 1e-5 gauge 1.5", "lies outside the 1.2 m bar"),
    "negative modulus": ("pulse halfsine 1e8 1e-5 youngs -5", "must be a positive number"),
    "no pulse": ("", "needs 'pulse"),
    "unknown pulse": ("pulse square 1 2", "pulse must be"),
    "pulse missing numbers": ("pulse halfsine 1e8", "Expected floating point parameter instead of 'output'"),
    "malformed pulse file": ("pulse table bad_pulse.txt", "bad_pulse.txt:2"),
    "missing pulse file": ("pulse table none.txt", "none.txt"),
    "unknown keyword": ("pulse halfsine 1e8 1e-5 colour red", "Unknown fix shpb/bar keyword"),
    "unknown bar": ("pulse halfsine 1e8 1e-5 bar brass-12mm", "bar 'brass-12mm' not found"),
    "far end on incident": ("pulse halfsine 1e8 1e-5 far_end free", "far_end applies to the"),
    "zero dispersion diameter": ("pulse halfsine 1e8 1e-5 dispersion yes dispersion_diameter 0",
                                 "dispersion_diameter must be > 0, got 0"),
    "negative pulse_at": ("pulse halfsine 1e8 1e-5 pulse_at -0.1", "pulse_at must be >= 0, got -0.1"),
    "pulse_at beyond the bar": ("pulse halfsine 1e8 1e-5 pulse_at 1.5",
                                "pulse_at 1.5 m lies beyond the far end of the 1.2 m bar"),
    # a third entry: keywords of the transmitted bar
    "pulse_at on transmitted": ("pulse halfsine 1e8 1e-5", "pulse_at applies to the incident bar",
                                "pulse_at 0.6"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_gives_clear_error(tmp_path, name):
    args, expected, *transmitted = BAD[name]
    tmp_path.mkdir(exist_ok=True)
    (tmp_path / "bad_pulse.txt").write_text("0 0\n1e-6 fast\n2e-6 0\n")
    res = run(bar_deck(incident=args, transmitted=" ".join(transmitted), nsteps=10), tmp_path)
    assert res.returncode > 0 and res.error, res.stdout[-400:]
    assert expected in res.error, res.error


def test_dispersion_follows_pochhammer_chree(tmp_path):
    """A 10 µs half-sine has content up to a/Lambda ~ 0.4 in a 19 mm bar: with dispersion on,
    the incident wave at the mid-bar gauge is the pulse dispersed over the 0.6 m it travelled,
    as an independent Python solution of the Pochhammer frequency equation predicts."""
    from pochhammer import disperse, first_mode

    # Rayleigh's long-wave limit, c/c0 = 1 - nu^2 pi^2 (a/Lambda)^2, checks the Python roots
    small = np.array([0.01, 0.02])
    rayleigh = 1 - 0.3**2 * np.pi**2 * small**2
    assert np.allclose(first_mode(E_BAR, RHO_BAR, 0.3, D_BAR / 2, small) / C0, rayleigh, atol=2e-6)

    amp, dur = 60e6, 10e-6
    run_ok(bar_deck(incident=f"pulse halfsine {amp} {dur} face -0.010 dispersion yes",
           nsteps=int(0.5 * dur / DT)), tmp_path)
    g = read_gauges(tmp_path / "inc.csv")
    t, toward = g["time_s"], g["gauge1_toward_specimen"]
    dt_bar = t[1] - t[0]
    travelled = g["length"] - 0.6
    tp = t - g["pulse_start"]    # with dispersion the pulse starts a little late
    pulse = -amp / E_BAR * np.sin(np.pi * np.clip(tp, 0, dur) / dur) * (tp <= dur)
    predicted = np.interp(t - travelled / C0, t, disperse(pulse, dt_bar, travelled, E_BAR,
                                                          RHO_BAR, 0.3, D_BAR / 2), left=0.0)
    plain = np.interp(t - travelled / C0, t, pulse, left=0.0)
    window = t < travelled / C0 + g["pulse_start"] + 3 * dur
    err = np.max(np.abs(toward - predicted)[window]) / (amp / E_BAR)
    effect = np.max(np.abs(plain - predicted)[window]) / (amp / E_BAR)
    print(f"dispersed incident wave vs independent Pochhammer-Chree: {err:.2e} of the amplitude; "
          f"dispersion itself changes the wave by {effect:.2e}")
    assert effect > 0.05, "the pulse is too long to show dispersion"
    assert err < 0.01
    # energy arrives late: a trailing oscillation, no precursor beyond the smoothing of the front
    assert np.min(toward[window]) > -amp / E_BAR
    # and the front is smooth: no jump at the 1D arrival of the pulse start
    i_front = np.argmin(np.abs(t - (travelled / C0 + g["pulse_start"])))
    assert np.max(np.abs(np.diff(toward[i_front - 50:i_front + 50]))) < 0.01 * amp / E_BAR


def trapezoid(t, amp, rise, plateau, fall):
    """Compressive trapezoid pulse of fix shpb/bar as a function of pulse time."""
    up = np.clip(t / rise, 0, 1)
    down = np.clip((rise + plateau + fall - t) / fall, 0, 1)
    return amp * np.minimum(up, down) * (t >= 0)


def test_dispersed_record_ends_on_the_wave_not_on_an_artefact(tmp_path):
    """A long pulse reflected by a free bar end is still on its plateau at the end of the run.
    With dispersion the reflected (away) column is the independent Pochhammer-Chree
    prediction up to its last written sample: the record is continued smoothly past its end
    before it is dispersed (taken as zero after its end, the last samples came out at 2/3 of
    the wave), and the last stretch, which the continuation still reaches, is not written."""
    from pochhammer import disperse

    amp, rise, plateau = 50e6, 10e-6, 60e-6
    nsteps = int(55e-6 / DT)
    run_ok(bar_deck(incident=f"pulse trapezoid {amp} {rise} {plateau} {rise} face -0.010 "
                    "dispersion yes", nsteps=nsteps, thermo="f_inc[6]"), tmp_path)
    g = read_gauges(tmp_path / "inc.csv")
    t, away = g["time_s"], g["gauge1_away_from_specimen"]
    dt_bar = t[1] - t[0]
    # free end: the reflected wave is the pulse inverted, dispersed over L + a in all
    travelled = g["length"] + 0.6
    t_long = np.arange(len(t) + int(60e-6 / dt_bar)) * dt_bar
    pulse = -trapezoid(t_long - g["pulse_start"], amp, rise, plateau, rise) / E_BAR
    dispersed = disperse(pulse, dt_bar, travelled, E_BAR, RHO_BAR, 0.3, D_BAR / 2)
    predicted = -np.interp(t - travelled / C0, t_long, dispersed, left=0.0)
    scale = amp / E_BAR
    assert predicted[-1] > 0.97 * scale, "the run ends before the reflected plateau arrives"
    err = np.abs(away - predicted) / scale
    print(f"reflected wave vs independent Pochhammer-Chree: {err.max():.2e} of the amplitude, "
          f"{err[-1]:.2e} at the last sample")
    assert err.max() < 0.005    # 1.0e-3 seen, 7e-5 at the last sample
    assert err[-1] < 0.005
    # the record stops a few Airy scales (3 a nu^2 r^2 / 4 c0^3)^(1/3) = 3.1 us before the
    # end of the run plus a/c0, the end of what the run determines
    t_determined = g["offset"] + nsteps * DT + 0.6 / C0
    airy = (3 * 0.6 * 0.3**2 * (D_BAR / 2) ** 2 / (4 * C0**3)) ** (1 / 3)
    assert 2 * airy < t_determined - t[-1] < 5 * airy


def test_pulse_at_gives_back_the_measured_wave_at_its_gauge(tmp_path):
    """pulse_at a: the pulse table is the incident wave as it passes a (a measured wave, from
    a gauge there). With dispersion, the incident (toward) column at a gauge at a is the table
    itself, on the time the 1D bar takes from the far end, and the specimen receives the
    pulse dispersed over a only (the face force differs from the default, dispersed over L).
    Without dispersion pulse_at changes nothing."""
    amp, dur = 60e6, 10e-6
    tp = np.arange(0, dur + 1e-9, 1e-7)
    table = amp * np.sin(np.pi * tp / dur) ** 2    # smooth, like a measured wave
    tmp_path.mkdir(exist_ok=True)
    lines = "".join(f"{a!r} {b!r}\n" for a, b in zip(tp, table))
    for name in ("given", "default", "plain_given", "plain_default"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "pulse.txt").write_text("# time stress\n" + lines)
    common = "pulse table pulse.txt gauge 0.6"
    nsteps = int(30e-6 / DT)
    runs = {}
    for name, args in (("given", " dispersion yes pulse_at 0.6"), ("default", " dispersion yes")):
        runs[name] = run_ok(bar_deck(incident=common + args, nsteps=nsteps, thermo="f_inc[2]"),
                            tmp_path / name)
    g = read_gauges(tmp_path / "given" / "inc.csv")
    assert "pulse_at" in (tmp_path / "given" / "inc.csv").read_text()[:1000]
    t, toward = g["time_s"], g["gauge1_toward_specimen"]
    delay = (g["length"] - 0.6) / C0 + g["pulse_start"]
    expected = -np.interp(t - delay, tp, table, left=0.0, right=0.0) / E_BAR
    err = np.max(np.abs(toward - expected)) / (amp / E_BAR)
    d = read_gauges(tmp_path / "default" / "inc.csv")
    n = min(len(t), len(d["time_s"]))
    shift = np.max(np.abs(d["gauge1_toward_specimen"][:n] - toward[:n])) / (amp / E_BAR)
    f_given, f_default = runs["given"].thermo()["f_inc[2]"], runs["default"].thermo()["f_inc[2]"]
    force_change = np.max(np.abs(f_given - f_default)) / np.max(f_default)
    print(f"pulse_at 0.6: incident wave at the gauge vs the table {err:.1e} of the amplitude "
          f"(default: dispersed over L - a, {shift:.2f}); face force changes by {force_change:.3f}")
    assert err < 2e-3    # 4e-5 seen
    assert shift > 0.05
    assert np.max(f_default) > 0.1 * amp * AREA    # the pulse reached the disc (0.22 seen)
    assert force_change > 0.02

    # without dispersion the bar carries the wave unchanged: identical records and forces
    for name, args in (("plain_given", " pulse_at 0.6"), ("plain_default", "")):
        runs[name] = run_ok(bar_deck(incident=common + args, nsteps=200, thermo="f_inc[2]"),
                            tmp_path / name)
    body = [[l for l in (tmp_path / name / "inc.csv").read_text().splitlines()
             if not l.startswith("#")] for name in ("plain_given", "plain_default")]
    assert body[0] == body[1]
    assert np.array_equal(runs["plain_given"].thermo()["f_inc[2]"],
                          runs["plain_default"].thermo()["f_inc[2]"])


def test_output_once_at_the_end_equals_output_after_every_run(tmp_path):
    """output_each_run no + fix_modify write_output after chunked runs writes the same file
    as writing after every run; before any run, or without output, it is an error."""
    chunked = "\n".join(["run 100 pre no post no"] * 4)
    pulse = "pulse halfsine 1e8 1e-5"
    every = run_ok(bar_deck(incident=pulse, extra="", nsteps=100) + chunked, tmp_path / "every")
    once = run_ok(bar_deck(incident=f"{pulse} output_each_run no", nsteps=100) + chunked
                  + "\nfix_modify inc write_output\n", tmp_path / "once")
    assert every and once
    assert (tmp_path / "once" / "inc.csv").read_text() == (tmp_path / "every" / "inc.csv").read_text()
    # the transmitted bar kept output_each_run yes: written after the last run anyway
    assert (tmp_path / "once" / "tra.csv").read_text() == (tmp_path / "every" / "tra.csv").read_text()
    early = SPECIMEN.format(gc="constant 1e12") + f"""
fix             inc all shpb/bar incident y {pulse} output inc.csv output_each_run no
fix             tra all shpb/bar transmitted y
fix_modify      inc write_output
"""
    res = run(early, tmp_path / "early")
    assert res.returncode > 0 and "no run yet" in res.error, res.error
    nofile = bar_deck(incident=pulse, nsteps=10).replace(" output inc.csv", "") + \
        "fix_modify inc write_output\n"
    res = run(nofile, tmp_path / "nofile")
    assert res.returncode > 0 and "has no output file" in res.error, res.error
