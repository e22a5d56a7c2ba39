// A robot you can see (issue 29.5, docs/robots.md "A robot you can see"): a URDF run writes
// links.csv, each link's frame origin over time by forward kinematics of the run's DART model from
// the simulated q; `fxsmc plot` draws the motion from it (motion.png, motion.gif). Other runs
// write no such file.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/process.hpp"

using namespace fxsmc::test;

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table read_table(const fs::path& p) {
  Table t;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return t;
  t.header = split_csv(line);
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (const std::string& c : split_csv(line)) r.push_back(std::strtod(c.c_str(), nullptr));
    t.rows.push_back(r);
  }
  return t;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fxsmc_motion_" + name);
  fs::remove_all(d);
  return d;
}

/// `fxsmc simulate configs/robots/<robot>.toml --out DIR --set ...` (must succeed with `code`).
fs::path simulate(const std::string& robot, const std::string& name,
                  const std::vector<std::string>& sets, int code = 0) {
  const fs::path out = fresh(name);
  std::vector<std::string> args = {kCli, "simulate", kSrc + "/configs/robots/" + robot + ".toml",
                                   "--out", out.string()};
  for (const std::string& s : sets) {
    args.emplace_back("--set");
    args.push_back(s);
  }
  const Outcome o = run_cli(args);
  EXPECT_TRUE(o.exited && o.code == code) << o.describe();
  return out;
}

/// The x of <joint name="NAME"><origin xyz="x ..."> in the URDF text (its length to the next
/// joint along the link, for the planar arm whose links lie along their x axes).
double joint_offset_x(const std::string& urdf, const std::string& name) {
  const std::size_t j = urdf.find("<joint name=\"" + name + "\"");
  EXPECT_NE(j, std::string::npos) << name;
  const std::size_t o = urdf.find("xyz=\"", urdf.find("<origin", j));
  return std::strtod(urdf.c_str() + o + 5, nullptr);
}

}  // namespace

// The file a URDF run writes: t, then x, y, z of every link (the URDF's links in chain order),
// one row per timeseries.csv row (every output.every-th sample), the same t column.
TEST(Motion, UrdfRunWritesLinksCsvAtTheOutputRate) {
  const fs::path out = simulate("planar3", "rate", {"simulation.t_final=0.5", "output.every=7"});
  ASSERT_TRUE(fs::exists(out / "links.csv"));
  const Table links = read_table(out / "links.csv");
  const Table ts = read_table(out / "timeseries.csv");
  const std::vector<std::string> want = {"t",       "base_x",  "base_y",  "base_z",  "link1_x",
                                         "link1_y", "link1_z", "link2_x", "link2_y", "link2_z",
                                         "link3_x", "link3_y", "link3_z"};
  EXPECT_EQ(links.header, want);
  // 501 samples, every 7th kept: samples 0, 7, ..., 497 (72 rows), as timeseries.csv.
  ASSERT_EQ(links.rows.size(), 72u);
  ASSERT_EQ(links.rows.size(), ts.rows.size());
  for (std::size_t k = 0; k < ts.rows.size(); ++k) {
    EXPECT_EQ(links.rows[k][0], ts.rows[k][ts.col("t")]) << k;
    EXPECT_EQ(links.rows[k].size(), want.size()) << k;
  }
  // metrics.json names the chain the plot joins: base <- link1 <- link2 <- link3.
  const std::string m = slurp((out / "metrics.json").string());
  EXPECT_NE(m.find("\"link_parents\": [\n      -1,\n      0,\n      1,\n      2\n    ]"),
            std::string::npos)
      << m;
}

// The positions mean what they say: for the planar arm (every joint about -y, links along their
// x axes), link i+1's frame origin is sum_{k<=i} l_k (cos, 0, sin)(q_1 + ... + q_k), computed by
// hand from q of timeseries.csv and the link lengths read from the URDF. The last frame (link3's
// origin, the chain's end) and every other frame agree with DART's to 1e-9 m.
TEST(Motion, PlanarArmLinksAreTheHandForwardKinematicsOfQ) {
  const fs::path out = simulate("planar3", "fk", {"simulation.t_final=2", "output.every=10"});
  const std::string urdf = slurp(kSrc + "/configs/robots/planar3.urdf");
  const double l1 = joint_offset_x(urdf, "joint2");
  const double l2 = joint_offset_x(urdf, "joint3");
  EXPECT_EQ(l1, 0.5);
  EXPECT_EQ(l2, 0.4);
  const Table links = read_table(out / "links.csv");
  const Table ts = read_table(out / "timeseries.csv");
  ASSERT_EQ(links.rows.size(), 201u);
  ASSERT_EQ(links.rows.size(), ts.rows.size());
  double worst = 0.0;
  double travel = 0.0;  // how far the end frame moved (the check is not of a resting arm)
  for (std::size_t k = 0; k < ts.rows.size(); ++k) {
    const double q1 = ts.rows[k][ts.col("x1_1")];
    const double q2 = ts.rows[k][ts.col("x1_2")];
    const std::map<std::string, std::array<double, 3>> hand = {
        {"base", {0.0, 0.0, 0.0}},
        {"link1", {0.0, 0.0, 0.0}},
        {"link2", {l1 * std::cos(q1), 0.0, l1 * std::sin(q1)}},
        {"link3",
         {l1 * std::cos(q1) + l2 * std::cos(q1 + q2), 0.0,
          l1 * std::sin(q1) + l2 * std::sin(q1 + q2)}}};
    for (const auto& [link, p] : hand) {
      for (int c = 0; c < 3; ++c) {
        const std::string name = link + "_" + "xyz"[c];
        const double got = links.rows[k][links.col(name)];
        worst = std::max(worst, std::abs(got - p[static_cast<std::size_t>(c)]));
        EXPECT_NEAR(got, p[static_cast<std::size_t>(c)], 1e-9) << name << " at row " << k;
      }
    }
    const std::size_t x = links.col("link3_x");
    const std::size_t z = links.col("link3_z");
    travel = std::max(travel, std::hypot(links.rows[k][x] - links.rows[0][x],
                                         links.rows[k][z] - links.rows[0][z]));
  }
  EXPECT_GT(travel, 0.1);  // m
  std::printf("planar3: max |DART - hand FK| = %.3g m over %zu rows; end frame moved %.3f m\n",
              worst, links.rows.size(), travel);
}

// A run stopped early (diverged) writes the positions up to the stop: as many rows as
// timeseries.csv, the last at the stop.
TEST(Motion, StoppedRunWritesLinksUpToTheStop) {
  const fs::path out =
      simulate("planar3", "stop", {"simulation.t_final=2", "simulation.max_abs=30"}, 3);
  ASSERT_TRUE(fs::exists(out / "links.csv"));
  const Table links = read_table(out / "links.csv");
  const Table ts = read_table(out / "timeseries.csv");
  ASSERT_EQ(links.rows.size(), ts.rows.size());
  ASSERT_GT(links.rows.size(), 10u);  // |u_1| passes 30 N m after 0.04 s, before 1.1 s
  EXPECT_LT(links.rows.back()[0], 2.0);
  EXPECT_EQ(links.rows.back()[0], ts.rows.back()[0]);
}

// Other plants write what they wrote before: no links.csv.
TEST(Motion, OtherRunsWriteNoLinksFile) {
  const fs::path one = fresh("paper");
  const Outcome a = run_cli({kCli, "simulate", kSrc + "/configs/paper/ffsmc.toml", "--out",
                             one.string(), "--set", "simulation.t_final=0.2"});
  ASSERT_TRUE(a.exited && a.code == 0) << a.describe();
  EXPECT_FALSE(fs::exists(one / "links.csv"));
  const fs::path two = fresh("two_link");
  const Outcome b = run_cli({kCli, "simulate", kSrc + "/configs/examples/two_link.toml", "--out",
                             two.string(), "--set", "simulation.t_final=0.2"});
  ASSERT_TRUE(b.exited && b.code == 0) << b.describe();
  EXPECT_TRUE(fs::exists(two / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(two / "links.csv"));
}

// `fxsmc plot` on a shipped robot's run draws the motion: motion.png (the stick figures) and an
// animated motion.gif of more than one frame (Pillow counts them).
TEST(Motion, PlotDrawsTheMotionFigureAndGif) {
  if (shell("/usr/bin/python3 -c 'import matplotlib, numpy, PIL' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib, numpy or Pillow";
  }
  const fs::path out = simulate("puma560", "plot", {"simulation.t_final=1", "output.every=10"});
  const fs::path fig = out / "figures";
  const Outcome o =
      run_cli({kCli, "plot", out.string(), "--only", "motion", "--formats", "png", "--dpi", "30"});
  ASSERT_TRUE(o.exited && o.code == 0) << o.describe();
  EXPECT_TRUE(fs::exists(fig / "motion.png"));
  ASSERT_TRUE(fs::exists(fig / "motion.gif"));
  EXPECT_FALSE(fs::exists(fig / "fig3.png"));  // --only motion
  const fs::path frames = out / "frames.txt";
  ASSERT_EQ(shell("/usr/bin/python3 -c \"from PIL import Image; "
                  "print(Image.open('" +
                  (fig / "motion.gif").string() + "').n_frames)\" > " + frames.string()),
            0);
  const int n = std::atoi(slurp(frames.string()).c_str());
  EXPECT_GT(n, 1);
  std::printf("puma560: motion.gif has %d frames\n", n);
}
