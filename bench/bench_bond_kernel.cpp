// The bond loop alone (no LAMMPS): a simple-cubic block, delta = 3.0001 dx, a smooth
// deformation, nothing breaks. Times the vectorised loop of the pair style
// (peri_bond_kernel.h over a BondTable) against a plain scalar half-list loop of the same
// bonds (structure of arrays, one sqrt and one division per bond, partner forces
// scattered), side by side in one run, and checks that they agree.
//
//   build/bench_bond_kernel [NX NY NZ] [STEPS]      (default 60 60 56, 20 steps)

#include "peri_bond_kernel.h"
#include "peri_bond_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

using namespace PeriShpb;

namespace {

double now()
{
  // CPU time of this thread: on a shared machine the wall clock also counts other runs
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Block {
  int n = 0;
  std::vector<double> x, x0;    // 3 n
  std::vector<int> start, partner;
  std::vector<double> r0, weight;
};

Block make_block(int nx, int ny, int nz, double dx, double m)
{
  Block b;
  b.n = nx * ny * nz;
  b.x.resize(3 * b.n);
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        const int a = i + nx * (j + ny * k);
        b.x[3 * a] = i * dx;
        b.x[3 * a + 1] = j * dx;
        b.x[3 * a + 2] = k * dx;
      }
  b.x0 = b.x;
  const int reach = (int) std::ceil(m);
  const double delta = m * dx;
  b.start.assign(b.n + 1, 0);
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        const int a = i + nx * (j + ny * k);
        for (int c = -reach; c <= reach; c++)
          for (int bb = -reach; bb <= reach; bb++)
            for (int aa = -reach; aa <= reach; aa++) {
              const int ii = i + aa, jj = j + bb, kk = k + c;
              if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny || kk >= nz) continue;
              if (!aa && !bb && !c) continue;
              const int p = ii + nx * (jj + ny * kk);
              const double d[3] = {b.x[3 * p] - b.x[3 * a], b.x[3 * p + 1] - b.x[3 * a + 1],
                                   b.x[3 * p + 2] - b.x[3 * a + 2]};
              const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
              if (r > delta) continue;
              b.partner.push_back(p);
              b.r0.push_back(r);
              b.weight.push_back(1.0);
            }
        b.start[a + 1] = (int) b.partner.size();
      }
  // a smooth deformation of about 1e-4 strain
  for (int a = 0; a < b.n; a++) {
    const double *p = &b.x0[3 * a];
    b.x[3 * a] +=
        1e-4 * dx * nx * 0.1 * std::sin(p[0] / (nx * dx) * 3.1) * std::cos(p[1] / (ny * dx));
    b.x[3 * a + 1] += 1e-4 * dx * ny * 0.1 * std::sin(p[2] / (nz * dx) * 2.3);
    b.x[3 * a + 2] += 1e-4 * dx * nz * 0.1 * std::cos(p[0] / (nx * dx) * 1.7);
  }
  return b;
}

// kept out of line, so that profiles show the loop by name
__attribute__((noinline)) void vector_forces(const BondTable &table, const BondSlots &slots,
                                             const double *cw, const GlobalCriterion &crit,
                                             std::vector<BrokenLanes> &broken)
{
  bond_loop<false>(table, slots, cw, crit, broken);
}

}    // namespace

int main(int argc, char **argv)
{
  int nx = 60, ny = 60, nz = 56, steps = 20;
  if (argc >= 4) nx = std::atoi(argv[1]), ny = std::atoi(argv[2]), nz = std::atoi(argv[3]);
  if (argc >= 5) steps = std::atoi(argv[4]);
  const double dx = 1e-4, c = 1.0e22, vol = dx * dx * dx;
  Block b = make_block(nx, ny, nz, dx, 3.0001);
  const size_t nbond = b.partner.size() / 2;

  std::vector<const double *> r0_rows, w_rows;
  std::vector<std::uint16_t> slot;
  for (int i = 0; i < b.n; i++) {
    r0_rows.push_back(b.r0.data() + b.start[i]);
    w_rows.push_back(b.weight.data() + b.start[i]);
    for (int k = b.start[i]; k < b.start[i + 1]; k++) slot.push_back(k - b.start[i]);
  }
  std::vector<int> type(b.n, 1);
  BondTableInput in;
  in.nown = in.nall = b.n;
  in.x = b.x.data();
  in.spacing = dx;
  in.start = b.start.data();
  in.partner = b.partner.data();
  in.slot = slot.data();
  in.r0 = r0_rows.data();
  in.weight = w_rows.data();
  in.type = type.data();
  BondTable table;
  double t0 = now();
  table.build(in);
  const double t_first = now() - t0;
  t0 = now();
  table.build(in);    // as after a neighbor list build: the table's memory is reused
  const double t_build = now() - t0;

  const int ns = table.nslot() + simd::WIDTH;
  std::vector<double> sx(ns, 0.0), sy(ns, 0.0), sz(ns, 0.0), sv(ns, vol), fx(ns), fy(ns), fz(ns);
  for (int p = 0; p < table.nslot(); p++) {
    const int i = table.slot_atom()[p];
    sx[p] = b.x[3 * i], sy[p] = b.x[3 * i + 1], sz[p] = b.x[3 * i + 2];
  }
  BondSlots slots{sx.data(), sy.data(), sz.data(), sv.data(), fx.data(), fy.data(), fz.data()};
  std::vector<double> cw(table.classes().size());
  for (size_t k = 0; k < cw.size(); k++) cw[k] = c * table.classes()[k].weight;
  std::vector<double> s0(cw.size(), 1.0);
  GlobalCriterion crit;
  crit.s0 = s0.data();
  std::vector<BrokenLanes> broken;

  // plain half list: bonds i < j, structure of arrays, scatter to j
  std::vector<int> hstart(b.n + 1, 0), hj;
  std::vector<double> hr0;
  for (int i = 0; i < b.n; i++) {
    for (int k = b.start[i]; k < b.start[i + 1]; k++)
      if (b.partner[k] > i) hj.push_back(b.partner[k]), hr0.push_back(b.r0[k]);
    hstart[i + 1] = (int) hj.size();
  }
  std::vector<double> px(b.n), py(b.n), pz(b.n), gx(b.n), gy(b.n), gz(b.n);
  for (int i = 0; i < b.n; i++) px[i] = b.x[3 * i], py[i] = b.x[3 * i + 1], pz[i] = b.x[3 * i + 2];
  auto plain = [&]() {
    std::fill(gx.begin(), gx.end(), 0.0);
    std::fill(gy.begin(), gy.end(), 0.0);
    std::fill(gz.begin(), gz.end(), 0.0);
    int nbreak = 0;
    for (int i = 0; i < b.n; i++) {
      double ax = 0, ay = 0, az = 0;
      for (int k = hstart[i]; k < hstart[i + 1]; k++) {
        const int j = hj[k];
        const double ddx = px[i] - px[j], ddy = py[i] - py[j], ddz = pz[i] - pz[j];
        const double r = std::sqrt(ddx * ddx + ddy * ddy + ddz * ddz);
        const double s = r / hr0[k] - 1.0;
        const double fb = -c * vol * s / r;
        ax += ddx * fb, ay += ddy * fb, az += ddz * fb;
        gx[j] -= ddx * fb, gy[j] -= ddy * fb, gz[j] -= ddz * fb;
        nbreak += s > 1.0;
      }
      gx[i] += ax, gy[i] += ay, gz[i] += az;
    }
    return nbreak;
  };
  auto vector_loop = [&]() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    std::fill(fz.begin(), fz.end(), 0.0);
    broken.clear();
    vector_forces(table, slots, cw.data(), crit, broken);
    return (int) broken.size();
  };

  double best_plain = 1e30, best_vec = 1e30;
  int sink = 0;
  for (int rep = 0; rep < 3; rep++) {
    t0 = now();
    for (int s = 0; s < steps; s++) sink += plain();
    best_plain = std::min(best_plain, now() - t0);
    t0 = now();
    for (int s = 0; s < steps; s++) sink += vector_loop();
    best_vec = std::min(best_vec, now() - t0);
  }
  double fmax = 0.0, dmax = 0.0;
  for (int p = 0; p < table.nown(); p++) {
    const int i = table.slot_atom()[p];
    fmax = std::max({fmax, std::fabs(gx[i]), std::fabs(gy[i]), std::fabs(gz[i])});
    dmax = std::max(
        {dmax, std::fabs(gx[i] - fx[p]), std::fabs(gy[i] - fy[p]), std::fabs(gz[i] - fz[p])});
  }
  std::printf("%d particles, %zu bonds, %d steps, %s\n", b.n, nbond, steps, simd::name());
  std::printf("table: %zu columns, %.1f%% contiguous, lanes %.1f%% full, %zu weight classes, "
              "%.2f bytes per bond, built in %.3f s (%.0f ns per bond; first build %.3f s)\n",
              table.columns().size(), 100.0 * table.contiguous_share(), 100.0 * table.lane_fill(),
              table.classes().size(), table.bytes() / table.nbonds(), t_build,
              t_build / nbond * 1e9, t_first);
  std::printf("plain scalar loop:  %.3f ns per bond-step\n", best_plain / steps / nbond * 1e9);
  std::printf("vectorised loop:    %.3f ns per bond-step (%.2fx)\n", best_vec / steps / nbond * 1e9,
              best_plain / best_vec);
  std::printf("max force difference / max force: %.2e%s\n", dmax / fmax, sink ? " (broken?)" : "");
  return dmax / fmax < 1e-10 ? 0 : 1;
}
