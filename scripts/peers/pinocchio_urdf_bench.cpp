// Pinocchio 4.1 (C++, header-only algorithms, -O3 -march=native) on a robot loaded from a URDF:
// the chain from the root to a tip link, as the model reduced to it (every joint off the chain
// locked at its neutral position, 0, with buildReducedModel: the locked subtrees' inertia is
// lumped into the chain link they hang from, as `rpr import urdf --tip` does). Times rnea, crba,
// aba, computeJointTorqueRegressor, forwardKinematics (and a few neighbours) over pre-generated
// random states within the joint limits and prints medians in ns per call; or writes
// Pinocchio's values on a few random states for the check against rpr (--check-out).
//
// One source, two programs (pinocchio-urdf-bench.sh beside it builds both):
//
//   pinocchio_urdf_model URDF TIP OUT    (built with -DRPR_URDF_MODEL, without -march=native)
//     parses the URDF with the wheel's compiled libpinocchio_parsers, reduces the model to the
//     chain and writes it as text: every joint's type, axis, placement, inertia and limits, the
//     tip frame, exactly (%.17g);
//   pinocchio_urdf_bench MODEL [--label NAME] [--gravity GX,GY,GZ] [--repeats R] [--states N]
//                        [--json FILE] [--check-out FILE K]
//     rebuilds that model joint by joint (the same joint models, placements and inertias) and
//     times it, built as ../shared/peers/bench_cpp.cpp is (-O3 -march=native, header-only).
//
// Why two: the wheel's libraries are built for the baseline x86-64 (Eigen's 16-byte alignment);
// a -march=native translation unit (64-byte alignment with AVX-512) that shares Eigen objects
// with them crashes (it did: a segfault inside buildModel). Text in between keeps the timed
// program exactly as the report arm's peer bench is compiled.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifdef RPR_URDF_MODEL
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#endif
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/regressor.hpp>

namespace pin = pinocchio;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

[[noreturn]] static void die(const std::string& msg) {
  std::fprintf(stderr, "pinocchio_urdf_bench: %s\n", msg.c_str());
  std::exit(2);
}

// ---- the model as text: one line per joint, then the tip frame
//   joint NAME PARENT TYPE AX AY AZ  R(9, row-major) P(3)  MASS C(3) I(9)  LOWER UPPER VELOCITY EFFORT
//         DAMPING FRICTION   (the URDF's <dynamics damping friction>: model.damping, model.friction)
//   tip NAME PARENT_JOINT R(9) P(3)
//   locked NAME...
static void put(std::ostream& o, double x) {
  char b[32];
  std::snprintf(b, sizeof b, " %.17g", x);
  o << b;
}
static void put_se3(std::ostream& o, const pin::SE3& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) put(o, m.rotation()(r, c));
  for (int k = 0; k < 3; ++k) put(o, m.translation()[k]);
}
static pin::SE3 get_se3(std::istream& in) {
  Matrix3d R;
  Vector3d p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in >> R(r, c);
  for (int k = 0; k < 3; ++k) in >> p[k];
  return pin::SE3(R, p);
}

#ifdef RPR_URDF_MODEL
// The model reduced to the chain from the root to `tip`'s parent joint, written as text.
int main(int argc, char** argv) {
  if (argc != 4) die("usage: pinocchio_urdf_model URDF TIP OUT");
  const std::string urdf = argv[1], tip = argv[2];
  pin::Model full;
  pin::urdf::buildModel(urdf, full);
  if (!full.existFrame(tip)) die("the URDF has no link or frame named '" + tip + "'");
  const pin::FrameIndex f = full.getFrameId(tip);
  std::set<pin::JointIndex> chain;
  for (pin::JointIndex j = full.frames[f].parentJoint; j > 0; j = full.parents[j]) chain.insert(j);
  std::vector<pin::JointIndex> lock;
  for (pin::JointIndex j = 1; j < (pin::JointIndex)full.njoints; ++j)
    if (!chain.count(j)) lock.push_back(j);
  const pin::Model model = lock.empty() ? full : pin::buildReducedModel(full, lock, pin::neutral(full));
  std::ostringstream o;
  for (pin::JointIndex j = 1; j < (pin::JointIndex)model.njoints; ++j) {
    const auto& jm = model.joints[j];
    const std::string type = jm.shortname();
    Vector3d axis = Vector3d::Zero();
    if (type == "JointModelRevoluteUnaligned") axis = boost::get<pin::JointModelRevoluteUnaligned>(jm.toVariant()).axis;
    else if (type == "JointModelPrismaticUnaligned") axis = boost::get<pin::JointModelPrismaticUnaligned>(jm.toVariant()).axis;
    else if (type.size() != 12 || type.compare(0, 10, "JointModel") != 0 || (type[10] != 'R' && type[10] != 'P'))
      die("joint " + model.names[j] + " is a " + type + ": only revolute and prismatic joints are supported");
    if (jm.nq() != 1 || jm.nv() != 1) die("joint " + model.names[j] + " has nq or nv != 1");
    const int iq = jm.idx_q();
    o << "joint " << model.names[j] << ' ' << model.parents[j] << ' ' << type;
    for (int k = 0; k < 3; ++k) put(o, axis[k]);
    put_se3(o, model.jointPlacements[j]);
    const pin::Inertia& Y = model.inertias[j];
    put(o, Y.mass());
    for (int k = 0; k < 3; ++k) put(o, Y.lever()[k]);
    const Matrix3d I = Y.inertia().matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) put(o, I(r, c));
    put(o, model.lowerPositionLimit[iq]);
    put(o, model.upperPositionLimit[iq]);
    put(o, model.upperVelocityLimit[jm.idx_v()]);
    put(o, model.upperEffortLimit[jm.idx_v()]);
    put(o, model.damping[jm.idx_v()]);
    put(o, model.friction[jm.idx_v()]);
    o << '\n';
  }
  const pin::Frame& tf = model.frames[model.getFrameId(tip)];
  o << "tip " << tip << ' ' << tf.parentJoint;
  put_se3(o, tf.placement);
  o << "\nlocked";
  for (auto j : lock) o << ' ' << full.names[j];
  o << '\n';
  std::ofstream out(argv[3]);
  out << o.str();
  if (!out) die(std::string("cannot write ") + argv[3]);
  return 0;
}

#else  // the timed program

// Rebuilds the model written by pinocchio_urdf_model, joint by joint.
static pin::Model read_model(const std::string& file, std::string& tip, pin::FrameIndex& tip_frame,
                             std::string& locked) {
  std::ifstream in(file);
  if (!in) die("cannot read " + file);
  pin::Model model;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string what;
    l >> what;
    if (what == "joint") {
      std::string name, type;
      pin::JointIndex parent;
      Vector3d axis;
      l >> name >> parent >> type >> axis[0] >> axis[1] >> axis[2];
      const pin::SE3 placement = get_se3(l);
      double mass, lo, hi, vel, eff, damping, friction;
      Vector3d c;
      Matrix3d I;
      l >> mass >> c[0] >> c[1] >> c[2];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) l >> I(r, k);
      l >> lo >> hi >> vel >> eff >> damping >> friction;
      if (!l) die("bad joint line in " + file + ": " + line);
      pin::JointModel jm;
      if (type == "JointModelRX") jm = pin::JointModelRX();
      else if (type == "JointModelRY") jm = pin::JointModelRY();
      else if (type == "JointModelRZ") jm = pin::JointModelRZ();
      else if (type == "JointModelPX") jm = pin::JointModelPX();
      else if (type == "JointModelPY") jm = pin::JointModelPY();
      else if (type == "JointModelPZ") jm = pin::JointModelPZ();
      else if (type == "JointModelRevoluteUnaligned") jm = pin::JointModelRevoluteUnaligned(axis);
      else if (type == "JointModelPrismaticUnaligned") jm = pin::JointModelPrismaticUnaligned(axis);
      else die("unsupported joint type " + type);
      const pin::JointIndex j = model.addJoint(parent, jm, placement, name);
      const int iq = model.joints[j].idx_q(), iv = model.joints[j].idx_v();
      model.lowerPositionLimit[iq] = lo;
      model.upperPositionLimit[iq] = hi;
      model.lowerVelocityLimit[iv] = -vel;
      model.upperVelocityLimit[iv] = vel;
      model.lowerEffortLimit[iv] = -eff;
      model.upperEffortLimit[iv] = eff;
      model.damping[iv] = damping;
      model.friction[iv] = friction;
      model.inertias[j] = pin::Inertia(mass, c, I);
    } else if (what == "tip") {
      pin::JointIndex parent;
      l >> tip >> parent;
      const pin::SE3 placement = get_se3(l);
      if (!l) die("bad tip line in " + file);
      tip_frame = model.addFrame(pin::Frame(tip, parent, placement, pin::OP_FRAME));
    } else if (what == "locked") {
      std::getline(l, locked);
    }
  }
  if (model.njoints < 2 || tip.empty()) die(file + " has no joints or no tip");
  return model;
}

struct Stat {
  double median, min, p25, p75;
};
static Stat stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double f) { return v[std::min(v.size() - 1, (size_t)(f * (v.size() - 1) + 0.5))]; };
  return {at(0.5), v.front(), at(0.25), at(0.75)};
}

volatile double g_sink;

// Runs body() (which does `n` calls) `reps` times after one warm-up; ns per call.
template <class F>
static Stat bench(F body, int n, int reps) {
  g_sink = body();
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    double s = body();
    auto t1 = std::chrono::steady_clock::now();
    g_sink = s;
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
  }
  return stats(t);
}

// Random states within the joint limits (±pi / ±2 rad/s / ±50 N m where a limit is missing),
// state i in column i.
struct States {
  MatrixXd q, v, a, tau;
};
static States random_states(const pin::Model& m, int n, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  States s{MatrixXd(m.nq, n), MatrixXd(m.nv, n), MatrixXd(m.nv, n), MatrixXd(m.nv, n)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m.nq; ++j) {
      double lo = m.lowerPositionLimit[j], hi = m.upperPositionLimit[j];
      if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo) lo = -M_PI, hi = M_PI;
      const double vl = std::isfinite(m.upperVelocityLimit[j]) && m.upperVelocityLimit[j] > 0 ? m.upperVelocityLimit[j] : 2.0;
      const double el = std::isfinite(m.upperEffortLimit[j]) && m.upperEffortLimit[j] > 0 ? m.upperEffortLimit[j] : 50.0;
      s.q(j, i) = lo + (hi - lo) * u(rng);
      s.v(j, i) = vl * (2 * u(rng) - 1);
      s.a(j, i) = 5.0 * (2 * u(rng) - 1);
      s.tau(j, i) = el * (2 * u(rng) - 1);
    }
  return s;
}

static void json_vec(FILE* f, const VectorXd& v) {
  std::fputc('[', f);
  for (int i = 0; i < v.size(); ++i) std::fprintf(f, "%s%.17g", i ? ", " : "", v[i]);
  std::fputc(']', f);
}
static void json_mat(FILE* f, const MatrixXd& m) {
  std::fputc('[', f);
  for (int r = 0; r < m.rows(); ++r) {
    std::fputs(r ? ", " : "", f);
    json_vec(f, m.row(r).transpose());
  }
  std::fputc(']', f);
}

int main(int argc, char** argv) {
  if (argc < 2) die("usage: pinocchio_urdf_bench MODEL [--label NAME] [--gravity GX,GY,GZ] [--repeats R] "
                    "[--states N] [--json FILE] [--check-out FILE K]");
  const std::string file = argv[1];
  std::string label = "robot", json_out, check_out;
  int reps = 11, n = 100000, check_k = 0;
  Vector3d g(0, 0, -9.81);
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) die("missing value after " + a);
      return argv[++i];
    };
    if (a == "--label") label = next();
    else if (a == "--repeats") reps = std::atoi(next().c_str());
    else if (a == "--states") n = std::atoi(next().c_str());
    else if (a == "--json") json_out = next();
    else if (a == "--check-out") {
      check_out = next();
      check_k = std::atoi(next().c_str());
    } else if (a == "--gravity") {
      const std::string s = next();
      if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &g[0], &g[1], &g[2]) != 3) die("--gravity wants GX,GY,GZ");
    } else die("unknown argument " + a);
  }

  std::string tip, locked;
  pin::FrameIndex tip_frame = 0;
  pin::Model model = read_model(file, tip, tip_frame, locked);
  model.gravity.linear(g);
  pin::Data data(model);
  std::printf("%s: %d joints (", label.c_str(), (int)model.nv);
  for (int j = 1; j < model.njoints; ++j) std::printf("%s%s", j > 1 ? " " : "", model.names[j].c_str());
  std::printf(") to %s; locked:%s; gravity (%g, %g, %g)\n", tip.c_str(), locked.empty() ? " none" : locked.c_str(),
              g[0], g[1], g[2]);

  if (!check_out.empty()) {
    // Pinocchio's values on K random states, for the comparison with rpr (done by the script).
    States s = random_states(model, check_k, 20261216);
    FILE* f = std::fopen(check_out.c_str(), "w");
    if (!f) die("cannot write " + check_out);
    std::fprintf(f, "{\"robot\": \"%s\", \"tip\": \"%s\", \"joints\": [", label.c_str(), tip.c_str());
    for (int j = 1; j < model.njoints; ++j) std::fprintf(f, "%s\"%s\"", j > 1 ? ", " : "", model.names[j].c_str());
    std::fprintf(f, "], \"states\": [\n");
    for (int i = 0; i < check_k; ++i) {
      const VectorXd q = s.q.col(i), v = s.v.col(i), a = s.a.col(i), tau_in = s.tau.col(i);
      // The joints' viscous and Coulomb friction (model.damping, model.friction: the URDF's
      // <dynamics>), which rpr's torque includes and Pinocchio's rnea and aba leave out:
      // F = damping qd + friction sign(qd), sign(0) = 0.
      const VectorXd sign = v.unaryExpr([](double x) { return double((x > 0) - (x < 0)); });
      const VectorXd F = model.damping.cwiseProduct(v) + model.friction.cwiseProduct(sign);
      const VectorXd tau = pin::rnea(model, data, q, v, a) + F;
      pin::crba(model, data, q);
      MatrixXd M = data.M;
      M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
      const VectorXd tau_rigid = tau_in - F;
      const VectorXd ddq = pin::aba(model, data, q, v, tau_rigid);
      pin::framesForwardKinematics(model, data, q);
      const MatrixXd T = data.oMf[tip_frame].toHomogeneousMatrix();
      const char* keys[] = {"q", "qd", "qdd", "tau_in", "tau", "ddq"};
      const VectorXd* vals[] = {&q, &v, &a, &tau_in, &tau, &ddq};
      std::fprintf(f, "%s {", i ? "," : "");
      for (int k = 0; k < 6; ++k) {
        std::fprintf(f, "\"%s\": ", keys[k]);
        json_vec(f, *vals[k]);
        std::fprintf(f, ", ");
      }
      std::fprintf(f, "\"M\": ");
      json_mat(f, M);
      std::fprintf(f, ", \"T\": ");
      json_mat(f, T);
      std::fprintf(f, "}\n");
    }
    std::fprintf(f, "]}\n");
    std::fclose(f);
    return 0;
  }

  States s = random_states(model, n, 12345);
  std::vector<std::pair<std::string, Stat>> res;
  auto run = [&](const std::string& name, Stat st) {
    res.push_back({name, st});
    std::printf("  %-48s median %8.1f ns/call  (min %.1f, IQR %.1f-%.1f)\n", name.c_str(), st.median, st.min, st.p25,
                st.p75);
    std::fflush(stdout);
  };
  const int last = model.njoints - 1;
  run("pinocchio rnea", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::rnea(model, data, s.q.col(i), s.v.col(i), s.a.col(i)); acc += data.tau[0]; }
        return acc; }, n, reps));
  run("pinocchio nonLinearEffects", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::nonLinearEffects(model, data, s.q.col(i), s.v.col(i)); acc += data.nle[0]; }
        return acc; }, n, reps));
  run("pinocchio computeGeneralizedGravity", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::computeGeneralizedGravity(model, data, s.q.col(i)); acc += data.g[0]; }
        return acc; }, n, reps));
  run("pinocchio crba", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::crba(model, data, s.q.col(i)); acc += data.M(0, 0); }
        return acc; }, n, reps));
  run("pinocchio aba (tau := random)", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::aba(model, data, s.q.col(i), s.v.col(i), s.tau.col(i)); acc += data.ddq[0]; }
        return acc; }, n, reps));
  run("pinocchio computeJointTorqueRegressor", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) {
          pin::computeJointTorqueRegressor(model, data, s.q.col(i), s.v.col(i), s.a.col(i));
          acc += data.jointTorqueRegressor(0, data.jointTorqueRegressor.cols() - 1);
        }
        return acc; }, n, reps));
  run("pinocchio forwardKinematics (pos only)", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) { pin::forwardKinematics(model, data, s.q.col(i)); acc += data.oMi[last].translation()[0]; }
        return acc; }, n, reps));
  run("pinocchio forwardKinematics + tip frame", bench([&] {
        double acc = 0;
        for (int i = 0; i < n; ++i) {
          pin::forwardKinematics(model, data, s.q.col(i));
          acc += pin::updateFramePlacement(model, data, tip_frame).translation()[0];
        }
        return acc; }, n, reps));

  if (!json_out.empty()) {
    FILE* f = std::fopen(json_out.c_str(), "w");
    if (!f) die("cannot write " + json_out);
    std::fprintf(f, "{\n \"robot\": \"%s\",\n \"tip\": \"%s\",\n \"dof\": %d,\n \"states\": %d,\n \"repeats\": %d,\n"
                 " \"results\": {\n", label.c_str(), tip.c_str(), (int)model.nv, n, reps);
    for (size_t i = 0; i < res.size(); ++i)
      std::fprintf(f, "  \"%s\": {\"median_ns\": %.2f, \"min_ns\": %.2f, \"p25_ns\": %.2f, \"p75_ns\": %.2f}%s\n",
                   res[i].first.c_str(), res[i].second.median, res[i].second.min, res[i].second.p25,
                   res[i].second.p75, i + 1 < res.size() ? "," : "");
    std::fprintf(f, " }\n}\n");
    std::fclose(f);
  }
  return 0;
}
#endif
