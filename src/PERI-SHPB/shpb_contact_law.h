/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   Contact laws between a Hopkinson bar's end face and the specimen, as sub-models chosen
   by name (fix shpb/bar keyword `contact NAME ARGS`). Nothing here depends on LAMMPS
   (tests/unit/test_contact.cpp).

   A law gives the traction q(g) at a penetration g > 0 of the face into the specimen, on
   one of two supports:
     - TrueSurface: q is a pressure (Pa) on the projected area of points of the specimen's
       true surface (fix shpb/bar samples the surface and carries each sample with the
       particles around it);
     - ParticleCentres: q is a force density (N/m^3) on the volume of particles whose
       centres are past the face (the original penalty contact).

   Adding a law: one file with its class and factory, one line in shpb_contact_laws.def.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_CONTACT_LAW_H
#define PERI_SHPB_CONTACT_LAW_H

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace PeriShpb {

enum class ContactSupport { ParticleCentres, TrueSurface };

// What a law may take from the test besides its own coefficients; 0 means not known.
struct ContactSetting {
  double bar_youngs = 0.0, bar_poisson = 0.0;              // the bar's elastic constants
  double specimen_youngs = 0.0, specimen_poisson = 0.0;    // the specimen's
  double surface_radius = 0.0;    // curvature radius of the specimen surface at the contact
  double spacing = 0.0;           // particle spacing of the specimen (m)
  double density = 0.0;           // specimen mass density (kg/m^3)
  double time_step = 0.0;         // s
  double ramp = 0.0;              // on/off ramp length of laws that need one (m; 0: default)
};

// 1 / E* = (1 - nu1^2) / E1 + (1 - nu2^2) / E2: the contact modulus of two elastic bodies.
double contact_modulus(double youngs1, double poisson1, double youngs2, double poisson2);

// The contact modulus E* of a Hertz law from the setting (bar and specimen constants), with
// the checks that the setting has them and a surface radius; `law` names the law in errors.
double hertz_contact_modulus(const ContactSetting &setting, const std::string &law);

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  virtual std::string name() const = 0;
  virtual ContactSupport support() const = 0;
  // traction at penetration g (g <= 0: none), its derivative, and its integral from 0 to g
  // (energy per area or per volume); the three are consistent to round-off
  virtual double traction(double g) const = 0;
  virtual double stiffness(double g) const = 0;
  virtual double energy(double g) const = 0;
  // every coefficient the law was resolved to (written in restart files, checked on read)
  virtual std::vector<double> coefficients() const = 0;
  // one line for the log: the law, its equation and its resolved coefficients
  virtual std::string summary() const = 0;
};

// A traction linear in the penetration, q = K g: the shared body of laws that differ only in
// their support and units (penalty on particle centres, foundation on the true surface).
class LinearContactLaw : public ContactLaw {
 public:
  LinearContactLaw(std::string name, ContactSupport support, double k, std::string what) :
      name_(std::move(name)), support_(support), k_(k), what_(std::move(what))
  {
  }
  std::string name() const override { return name_; }
  ContactSupport support() const override { return support_; }
  double traction(double g) const override { return g > 0.0 ? k_ * g : 0.0; }
  double stiffness(double g) const override { return g > 0.0 ? k_ : 0.0; }
  double energy(double g) const override { return g > 0.0 ? 0.5 * k_ * g * g : 0.0; }
  std::vector<double> coefficients() const override { return {k_}; }
  std::string summary() const override { return name_ + ": " + what_ + std::to_string(k_); }

 private:
  std::string name_;
  ContactSupport support_;
  double k_;
  std::string what_;
};

// The registry (shpb_contact_laws.def): names, and the number of arguments each takes.
std::vector<std::string> contact_law_names();
// number of numeric arguments after the name; throws std::invalid_argument for an unknown
// name, listing the known ones
int contact_law_argument_count(const std::string &name);
// usage line of a law, for error messages
std::string contact_law_usage(const std::string &name);
// Throws std::invalid_argument with a message that says what to fix.
std::unique_ptr<ContactLaw> create_contact_law(const std::string &name,
                                               const std::vector<double> &args,
                                               const ContactSetting &setting);

// The contact force of a face that retreats by `compliance` per unit force (a bar end solved
// implicitly with its step): the F >= 0 with F = sum_s measure_s q(gap_s - compliance F),
// where gap_s is each point's penetration at zero force. The residual is monotone in F, so
// the root is unique; it is found by Newton's method inside a shrinking bracket (exact after
// a few steps for a piecewise-linear law). `guess` (e.g. the last step's force) only speeds
// it up. Only points with gap_s > 0 matter.
double solve_contact_force(const ContactLaw &law, const std::vector<double> &measure,
                           const std::vector<double> &gap, double compliance, double guess);

}    // namespace PeriShpb

#endif
