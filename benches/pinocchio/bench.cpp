// Pinocchio C++ reference timings for the cfsr criterion benchmarks.
//
// Usage: bench MODEL_DIR OUT.json
//
// MODEL_DIR holds ur5.bin, panda.bin and servicer.bin written by export_models.py (URDF on a
// free-flyer base, zero gravity). The models are loaded with
// Model::loadFromBinary so that this translation unit stays header-only and can
// be built with -march=native (see run.sh).
//
// Timed calls, all with Pinocchio's default Convention::LOCAL:
//   aba/<model>   pinocchio::aba(model, data, q, v, tau)
//   crba/<model>  pinocchio::crba(model, data, q)   (fills the upper triangle of
//                 data.M only, plus the armature on the diagonal; no
//                 symmetrisation)
//   rnea/<model>  pinocchio::rnea(model, data, q, v, a)
//   aba_chain/<n> pinocchio::aba on the serial chain described at build_chain().
//
// Inputs: kNumStates random states per model, cycled through in order. q comes
// from pinocchio::randomConfiguration (free-flyer base position uniform in
// [-1, 1]^3, base orientation uniform on SO(3), joint positions uniform within
// the model's limits); v, tau and a are i.i.d. standard normal.
//
// Statistic: each benchmark is calibrated (and warmed up) to batches of about
// kBatchSeconds; then kNumBatches rounds each run one batch of every benchmark
// in turn, so that slow phases of a noisy shared machine hit all benchmarks
// alike rather than a few. Each batch yields a mean ns per call; the reported
// value is the median over the batches of a benchmark.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"

#ifndef BENCH_CXXFLAGS
  #define BENCH_CXXFLAGS "unknown"
#endif

namespace
{
  using pinocchio::Data;
  using pinocchio::Model;
  using Eigen::VectorXd;
  using Clock = std::chrono::steady_clock;

  constexpr std::size_t kNumStates = 1000;
  constexpr int kNumBatches = 21;
  constexpr double kBatchSeconds = 0.2;
  constexpr int kMaxChainLength = 30;

  struct States
  {
    std::vector<VectorXd> q, v, u; // u is tau for ABA, a for RNEA.
  };

  // Keeps the compiler from discarding the computation that wrote *p.
  inline void escape(const void * p)
  {
    asm volatile("" : : "g"(p) : "memory");
  }

  // Bounds the free-flyer base position (joint 1) to [-1, 1]^3 so that
  // randomConfiguration can sample it; the URDF loader leaves it unbounded.
  void bound_base_position(Model & model)
  {
    const int idx_q = model.joints[1].idx_q();
    model.lowerPositionLimit.segment<3>(idx_q).setConstant(-1.0);
    model.upperPositionLimit.segment<3>(idx_q).setConstant(1.0);
  }

  States random_states(const Model & model, std::mt19937_64 & rng)
  {
    std::normal_distribution<double> normal;
    auto gaussian = [&](int n) {
      VectorXd x(n);
      for (int i = 0; i < n; ++i)
        x[i] = normal(rng);
      return x;
    };
    States s;
    for (std::size_t i = 0; i < kNumStates; ++i)
    {
      s.q.push_back(pinocchio::randomConfiguration(model));
      s.v.push_back(gaussian(model.nv));
      s.u.push_back(gaussian(model.nv));
    }
    return s;
  }

  // One benchmark: `run(passes)` times `passes` passes over all states and
  // returns the elapsed seconds.
  struct Benchmark
  {
    std::string id;
    std::function<double(long)> run;
    long passes = 0; // Passes per batch, from calibrate().
    std::vector<double> ns_per_call; // One entry per batch.
  };

  template<typename Call>
  std::function<double(long)> batch_runner(Call call)
  {
    return [call](long passes) {
      const auto t0 = Clock::now();
      for (long p = 0; p < passes; ++p)
        for (std::size_t i = 0; i < kNumStates; ++i)
          call(i);
      return std::chrono::duration<double>(Clock::now() - t0).count();
    };
  }

  // Picks passes per batch so that a batch lasts about kBatchSeconds; the
  // calibration runs and one extra batch double as warm-up.
  void calibrate(Benchmark & b)
  {
    long passes = 1;
    double seconds;
    while ((seconds = b.run(passes)) < 0.05)
      passes *= 2;
    b.passes = std::max(1L, std::lround(passes * kBatchSeconds / seconds));
    b.run(b.passes);
  }

  double median(std::vector<double> x)
  {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  }

  // A model with its workspace and inputs; owned by unique_ptr so that the
  // benchmark closures can keep references.
  struct Case
  {
    std::string name;
    Model model;
    Data data;
    States states;

    Case(std::string name_, const Model & model_, std::mt19937_64 & rng)
    : name(std::move(name_))
    , model(model_)
    , data(model)
    , states(random_states(model, rng))
    {
    }
  };

  Benchmark aba_benchmark(const std::string & id, Case & c)
  {
    return {id, batch_runner([&c](std::size_t i) {
              pinocchio::aba(c.model, c.data, c.states.q[i], c.states.v[i], c.states.u[i]);
              escape(c.data.ddq.data());
            })};
  }

  Benchmark crba_benchmark(const std::string & id, Case & c)
  {
    return {id, batch_runner([&c](std::size_t i) {
              pinocchio::crba(c.model, c.data, c.states.q[i]);
              escape(c.data.M.data());
            })};
  }

  Benchmark rnea_benchmark(const std::string & id, Case & c)
  {
    return {id, batch_runner([&c](std::size_t i) {
              pinocchio::rnea(c.model, c.data, c.states.q[i], c.states.v[i], c.states.u[i]);
              escape(c.data.tau.data());
            })};
  }

  // Sanity check that the model loaded and the algorithms agree:
  // rnea(q, v, aba(q, v, tau)) must give back tau.
  void check_aba_rnea_roundtrip(Case & c)
  {
    const States & s = c.states;
    const VectorXd ddq = pinocchio::aba(c.model, c.data, s.q[0], s.v[0], s.u[0]);
    const VectorXd tau = pinocchio::rnea(c.model, c.data, s.q[0], s.v[0], ddq);
    const double err = (tau - s.u[0]).norm();
    if (!(err < 1e-8 * (1.0 + s.u[0].norm())))
      throw std::runtime_error(c.name + ": ABA/RNEA round-trip error " + std::to_string(err));
  }

  // Serial chain for the ABA length sweep. The cfsr criterion bench
  // aba_chain/<n> must build the identical system:
  //
  //   base:    free-flyer joint attached to the world at the identity;
  //            body mass 100 kg, CoM at the joint origin,
  //            inertia about the CoM diag(10, 12, 14) kg m^2.
  //   joint k, k = 1..n: revolute about the local axis
  //              z if k % 3 == 1,  y if k % 3 == 2,  x if k % 3 == 0;
  //            parent: the base for k = 1, link k-1 otherwise;
  //            placement in the parent joint frame: identity rotation,
  //              translation [0.3, 0, 0] m (for k = 1 as well, from the base).
  //   link k:  mass 2 kg, CoM [0.15, 0, 0] m in the joint-k frame,
  //            inertia about the CoM (kg m^2)
  //              [[0.02,  0.001,  0     ],
  //               [0.001, 0.015,  0.0005],
  //               [0,     0.0005, 0.01  ]].
  //   gravity: zero.
  //
  // Sampling only (not part of the dynamics): base position bounded to
  // [-1, 1]^3 and revolute positions to [-pi, pi].
  Model build_chain(int n)
  {
    Model model;
    const auto base = model.addJoint(
      0, pinocchio::JointModelFreeFlyer(), pinocchio::SE3::Identity(), "base");
    model.appendBodyToJoint(
      base, pinocchio::Inertia(100.0, Eigen::Vector3d::Zero(),
                               Eigen::Vector3d(10.0, 12.0, 14.0).asDiagonal().toDenseMatrix()));

    Eigen::Matrix3d link_inertia;
    link_inertia << 0.02, 0.001, 0.0, 0.001, 0.015, 0.0005, 0.0, 0.0005, 0.01;
    const pinocchio::Inertia link(2.0, Eigen::Vector3d(0.15, 0.0, 0.0), link_inertia);
    const pinocchio::SE3 offset(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.0, 0.0));

    pinocchio::JointIndex parent = base;
    for (int k = 1; k <= n; ++k)
    {
      const std::string name = "joint" + std::to_string(k);
      pinocchio::JointIndex joint;
      switch (k % 3)
      {
      case 1:
        joint = model.addJoint(parent, pinocchio::JointModelRZ(), offset, name);
        break;
      case 2:
        joint = model.addJoint(parent, pinocchio::JointModelRY(), offset, name);
        break;
      default:
        joint = model.addJoint(parent, pinocchio::JointModelRX(), offset, name);
        break;
      }
      model.appendBodyToJoint(joint, link);
      parent = joint;
    }
    model.gravity.setZero();

    bound_base_position(model);
    model.lowerPositionLimit.tail(n).setConstant(-M_PI);
    model.upperPositionLimit.tail(n).setConstant(M_PI);
    return model;
  }

  std::string compiler_string()
  {
#if defined(__clang__)
    return "clang " __clang_version__;
#elif defined(__GNUC__)
    return "g++ " __VERSION__;
#else
    return "unknown";
#endif
  }

  void write_json(
    const std::string & path,
    const std::vector<std::unique_ptr<Case>> & urdf_cases,
    const std::vector<Benchmark> & benchmarks)
  {
    std::ofstream out(path);
    if (!out)
      throw std::runtime_error("cannot write " + path);
    out << std::fixed << std::setprecision(2);
    out << "{\n";
    out << "  \"pinocchio_version\": \"" << PINOCCHIO_VERSION << "\",\n";
    out << "  \"compiler\": \"" << compiler_string() << "\",\n";
    out << "  \"flags\": \"" << BENCH_CXXFLAGS << "\",\n";
    out << "  \"states_per_model\": " << kNumStates << ",\n";
    out << "  \"batches\": " << kNumBatches << ",\n";
    out << "  \"models\": {";
    for (std::size_t i = 0; i < urdf_cases.size(); ++i)
    {
      const Case & c = *urdf_cases[i];
      out << (i ? ", " : "") << "\"" << c.name << "\": {\"nq\": " << c.model.nq
          << ", \"nv\": " << c.model.nv << "}";
    }
    out << "},\n";
    out << "  \"results\": {\n";
    for (std::size_t i = 0; i < benchmarks.size(); ++i)
      out << "    \"" << benchmarks[i].id << "\": " << median(benchmarks[i].ns_per_call)
          << (i + 1 < benchmarks.size() ? ",\n" : "\n");
    out << "  }\n}\n";
  }
} // namespace

int main(int argc, char ** argv)
{
  if (argc != 3)
  {
    std::fprintf(stderr, "usage: %s MODEL_DIR OUT.json\n", argv[0]);
    return 2;
  }
  const std::string model_dir = argv[1];

  // randomConfiguration draws from std::rand; normals from rng.
  std::srand(42);
  std::mt19937_64 rng(42);

  try
  {
    std::vector<std::unique_ptr<Case>> urdf_cases, chain_cases;
    for (const std::string name : {"ur5", "panda", "servicer"})
    {
      Model model;
      model.loadFromBinary(model_dir + "/" + name + ".bin");
      bound_base_position(model);
      urdf_cases.push_back(std::make_unique<Case>(name, model, rng));
    }
    for (int n = 1; n <= kMaxChainLength; ++n)
      chain_cases.push_back(
        std::make_unique<Case>("chain " + std::to_string(n), build_chain(n), rng));

    std::vector<Benchmark> benchmarks;
    for (const auto & c : urdf_cases)
    {
      check_aba_rnea_roundtrip(*c);
      benchmarks.push_back(aba_benchmark("aba/" + c->name, *c));
      benchmarks.push_back(crba_benchmark("crba/" + c->name, *c));
      benchmarks.push_back(rnea_benchmark("rnea/" + c->name, *c));
    }
    for (int n = 1; n <= kMaxChainLength; ++n)
    {
      Case & c = *chain_cases[n - 1];
      check_aba_rnea_roundtrip(c);
      benchmarks.push_back(aba_benchmark("aba_chain/" + std::to_string(n), c));
    }

    std::fprintf(stderr, "calibrating %zu benchmarks\n", benchmarks.size());
    for (Benchmark & b : benchmarks)
      calibrate(b);
    for (int round = 1; round <= kNumBatches; ++round)
    {
      std::fprintf(stderr, "\rround %d/%d", round, kNumBatches);
      for (Benchmark & b : benchmarks)
        b.ns_per_call.push_back(b.run(b.passes) * 1e9 / (double(b.passes) * kNumStates));
    }
    std::fprintf(stderr, "\n");

    for (const Benchmark & b : benchmarks)
    {
      const auto [lo, hi] = std::minmax_element(b.ns_per_call.begin(), b.ns_per_call.end());
      std::printf(
        "%-14s median %9.1f ns  (min %9.1f, max %9.1f)\n", b.id.c_str(), median(b.ns_per_call),
        *lo, *hi);
    }
    write_json(argv[2], urdf_cases, benchmarks);
  }
  catch (const std::exception & e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
