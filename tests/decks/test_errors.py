"""Each malformed input stops with a clear LAMMPS error that says what to fix, never a crash."""

import pytest

from lmprun import ROOT, run

SETUP = """
units           si
boundary        s s s
atom_style      {atom_style}
atom_modify     map array
lattice         sc 1e-4
region          box block 0 6 0 6 0 6
create_box      1 box
create_atoms    1 box
{props}
{pair_style}
{pair_coeff}
{extra}
fix             1 all nve
run             1
"""

PROPS = "set group all density 4750\nset group all volume 1e-12"
GOOD_STYLE = "pair_style peri/pmb/rate rate constant 10"
GOOD_COEFF = "pair_coeff * * youngs 500e9 horizon 3.0001e-4 gc linear 27.13 43.80"

CASES = {
    # pair_style arguments
    "rate without value": (dict(pair_style="pair_style peri/pmb/rate rate"),
                           "missing argument"),
    "rate constant without value": (dict(pair_style="pair_style peri/pmb/rate rate constant"),
                                    "missing argument"),
    "unknown rate mode": (dict(pair_style="pair_style peri/pmb/rate rate bogus 1"),
                          "unknown rate 'bogus'"),
    "negative smoothing time": (dict(pair_style="pair_style peri/pmb/rate rate local -1"),
                                "smoothing time must be >= 0"),
    "unknown style keyword": (dict(pair_style="pair_style peri/pmb/rate colour red"),
                              "Unknown pair_style peri/pmb/rate keyword 'colour'"),
    "compat with an argument": (dict(pair_style="pair_style peri/pmb/rate/compat 1"),
                                "takes no arguments"),
    "compat as a keyword": (dict(pair_style="pair_style peri/pmb/rate compat"),
                            "use 'pair_style peri/pmb/rate/compat'"),
    "missing rate variable": (dict(pair_style="pair_style peri/pmb/rate rate v_nothere"),
                              "Variable 'nothere'"),
    "atom-style rate variable": (dict(pair_style="pair_style peri/pmb/rate rate v_a",
                                      props=PROPS + "\nvariable a atom x"),
                                 "must be equal-style"),
    "non-numeric rate": (dict(pair_style="pair_style peri/pmb/rate rate constant fast"),
                         "Expected floating point"),
    # pair_coeff arguments
    "compat coefficient count": (dict(pair_style="pair_style peri/pmb/rate/compat",
                                      pair_coeff="pair_coeff * * 1e22 3e-4 0.0005"),
                                 "takes exactly: I J c delta s00 alpha"),
    "compat negative delta": (dict(pair_style="pair_style peri/pmb/rate/compat",
                                   pair_coeff="pair_coeff * * 1e22 -3e-4 0.0005 0.25"),
                              "delta must be > 0"),
    "no horizon": (dict(pair_coeff="pair_coeff * * youngs 500e9 gc constant 43.8"),
                   "needs 'horizon DELTA'"),
    "zero horizon": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 0 gc constant 43.8"),
                     "horizon must be > 0"),
    "negative G_c": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 3e-4 gc constant -5"),
                     "G_c must be positive"),
    "negative slope": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 3e-4 gc linear -1 4"),
                       "slope of the linear G_c law"),
    "unknown law": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 3e-4 gc exponential 1 2"),
                    "unknown G_c law 'exponential'"),
    "law missing numbers": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 3e-4 gc linear 1"),
                            "takes 2 number(s), got 1"),
    "no G_c law": (dict(pair_coeff="pair_coeff * * youngs 500e9 horizon 3e-4"),
                   "needs a G_c law"),
    "no modulus": (dict(pair_coeff="pair_coeff * * horizon 3e-4 gc constant 43.8"),
                   "needs 'youngs E', 'c C' or a material file"),
    "extra coefficient": (dict(pair_coeff=GOOD_COEFF + " 7"), "Unknown pair_coeff peri/pmb/rate keyword '7'"),
    "non-numeric modulus": (dict(pair_coeff="pair_coeff * * youngs big horizon 3e-4 gc constant 1"),
                            "Expected floating point"),
    "bad type range": (dict(pair_coeff="pair_coeff 1 3 youngs 5e11 horizon 3e-4 gc constant 1"),
                       "Numeric index 3 is out of bounds"),
    "material not in file": (dict(pair_coeff=f"pair_coeff * * material {ROOT}/potentials/ZrB2-SiC.peri "
                                             "Unobtainium horizon 3e-4"),
                             "Material 'Unobtainium' not found"),
    "material file missing": (dict(pair_coeff="pair_coeff * * material nowhere.peri X horizon 3e-4"),
                              "nowhere.peri"),
    # set-up
    "wrong atom style": (dict(atom_style="atomic", props=""), "requires atom_style peri"),
    "missing volumes": (dict(props="set group all density 4750"),
                        "particle volumes (mean 1"),
    "compat without lattice scale": (dict(pair_style="pair_style peri/pmb/rate/compat",
                                          pair_coeff="pair_coeff * * 1e22 3e-4 0.0005 0.25",
                                          extra="fix PD all peri/dg quadrature none"),
                                     "needs fix peri/dg with 'quadrature lammps'"),
    "unknown fix keyword": (dict(extra="fix PD all peri/dg smoothing 3"),
                            "Unknown fix peri/dg keyword 'smoothing'"),
    "unknown quadrature": (dict(extra="fix PD all peri/dg quadrature gauss7"),
                           "Unknown fix peri/dg quadrature 'gauss7'"),
    "gauss with no points": (dict(extra="fix PD all peri/dg quadrature gauss 0"),
                             "takes 1 to 16 points per axis"),
    "gauss without count": (dict(extra="fix PD all peri/dg quadrature gauss"),
                            "missing argument"),
    "unknown correction": (dict(extra="fix PD all peri/dg correction magic"),
                           "Unknown fix peri/dg correction 'magic'"),
    "correction in compat mode": (dict(pair_style="pair_style peri/pmb/rate/compat",
                                       pair_coeff="pair_coeff * * 1e22 3e-4 0.0005 0.25",
                                       extra="fix PD all peri/dg quadrature lammps correction energy"),
                                  "not available with pair_style peri/pmb/rate/compat"),
    "isotropic correction in compat mode": (
        dict(pair_style="pair_style peri/pmb/rate/compat",
             pair_coeff="pair_coeff * * 1e22 3e-4 0.0005 0.25",
             extra="fix PD all peri/dg quadrature lammps correction isotropic"),
        "correction isotropic is not available with pair_style peri/pmb/rate/compat"),
    "fix on a subgroup": (dict(extra="group half id < 50\nfix PD half peri/dg"),
                          "must be defined for group all"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_malformed_input_gives_clear_error(tmp_path, name):
    overrides, expected = CASES[name]
    fields = dict(atom_style="peri", props=PROPS, pair_style=GOOD_STYLE, pair_coeff=GOOD_COEFF,
                  extra="")
    fields.update(overrides)
    res = run(SETUP.format(**fields), tmp_path)
    assert res.returncode > 0, f"expected a LAMMPS error, got return code {res.returncode}"
    assert res.error is not None, "no ERROR line: " + res.stdout[-500:]
    assert expected in res.error, res.error


def test_good_input_runs(tmp_path):
    """The baseline every error case departs from is itself valid."""
    fields = dict(atom_style="peri", props=PROPS, pair_style=GOOD_STYLE, pair_coeff=GOOD_COEFF,
                  extra="")
    res = run(SETUP.format(**fields), tmp_path)
    assert res.returncode == 0 and res.error is None, res.error

