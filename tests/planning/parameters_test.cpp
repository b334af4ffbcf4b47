#include <gtest/gtest.h>
#include <cmath>
#include "afford/planning/solve_settings.hpp"

#include "afford/planning/parameters.hpp"
#include "afford/planning/planner.hpp"

namespace afford {
namespace {

ParameterSet sample() {
  ParameterSet p;
  p.declare({"range", ParameterType::Double, 0.5, 0.0, 10.0, {}, "extension step"});
  p.declare({"max_nodes", ParameterType::Int, std::int64_t{1000}, 1, 1e6, {}, "roadmap size"});
  p.declare({"leaf_tracking", ParameterType::Bool, true, 0, 0, {}, "crossed foliation"});
  p.declare({"projector",
             ParameterType::Choice,
             std::string("progressive"),
             0,
             0,
             {"progressive", "dichotomy", "pointwise"},
             "path projector"});
  return p;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, DefaultsAndTypedAccess) {
  const ParameterSet p = sample();
  EXPECT_EQ(p.getDouble("range"), 0.5);
  EXPECT_EQ(p.getInt("max_nodes"), 1000);
  EXPECT_TRUE(p.getBool("leaf_tracking"));
  EXPECT_EQ(p.getChoice("projector"), "progressive");
  EXPECT_EQ(p.specs().size(), 4u);
  EXPECT_EQ(p.values().size(), 4u);
}

TEST(Parameters, SetFromStringParsesEachType) {
  ParameterSet p = sample();
  p.setFromAssignment("range=2.25");
  p.setFromString("max_nodes", "42");
  p.setFromString("leaf_tracking", "false");
  p.setFromString("projector", "dichotomy");
  EXPECT_EQ(p.getDouble("range"), 2.25);
  EXPECT_EQ(p.getInt("max_nodes"), 42);
  EXPECT_FALSE(p.getBool("leaf_tracking"));
  EXPECT_EQ(p.getChoice("projector"), "dichotomy");
  p.set("range", std::int64_t{3});  // an integer is a valid double
  EXPECT_EQ(p.getDouble("range"), 3.0);
  // Round trip through the written form.
  ParameterSet q = sample();
  for (const auto& [k, v] : p.values()) q.setFromString(k, formatParameterValue(v));
  EXPECT_EQ(q.values(), p.values());
}

TEST(Parameters, BadValuesAreRefusedNamingParameterValueAndRange) {
  ParameterSet p = sample();
  std::string m = messageOf([&] { p.setFromString("range", "12"); });
  EXPECT_NE(m.find("range"), std::string::npos) << m;
  EXPECT_NE(m.find("12"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 10]"), std::string::npos) << m;
  m = messageOf([&] { p.setFromString("max_nodes", "4.5"); });
  EXPECT_NE(m.find("not an integer"), std::string::npos) << m;
  m = messageOf([&] { p.setFromString("projector", "magic"); });
  EXPECT_NE(m.find("dichotomy"), std::string::npos) << m;
  m = messageOf([&] { p.setFromString("leaf_tracking", "maybe"); });
  EXPECT_NE(m.find("boolean"), std::string::npos) << m;
  m = messageOf([&] { p.setFromString("nope", "1"); });
  EXPECT_NE(m.find("declared: range, max_nodes"), std::string::npos) << m;
  m = messageOf([&] { p.setFromAssignment("range"); });
  EXPECT_NE(m.find("KEY=VALUE"), std::string::npos) << m;
  m = messageOf([&] { p.setFromString("range", "nan"); });
  EXPECT_NE(m.find("NaN"), std::string::npos) << m;
  // Refused values leave the old one.
  EXPECT_EQ(p.getDouble("range"), 0.5);
}

TEST(Parameters, DeclarationsAreChecked) {
  ParameterSet p = sample();
  EXPECT_THROW(p.declare({"range", ParameterType::Double, 1.0, 0, 1, {}, ""}),
               std::invalid_argument);
  EXPECT_THROW(p.declare({"x", ParameterType::Double, 5.0, 0, 1, {}, ""}), std::invalid_argument);
  EXPECT_THROW(p.declare({"c", ParameterType::Choice, std::string("a"), 0, 0, {}, ""}),
               std::invalid_argument);
  EXPECT_THROW(p.declare({"b", ParameterType::Bool, 1.0, 0, 0, {}, ""}), std::invalid_argument);
}

TEST(FoliationEstimators, MatchSeedDefinitions) {
  double d = -1, f = -1;
  foliationEstimators({}, d, f);
  EXPECT_EQ(d, 0.0);
  EXPECT_EQ(f, 0.0);
  // Equal exploration: zero variance; N_f / N_T = 4 / 40.
  foliationEstimators({10, 10, 10, 10}, d, f);
  EXPECT_NEAR(d, 0.0, 1e-15);
  EXPECT_NEAR(f, 0.1, 1e-15);
  // Fractions 0.75, 0.25: mean 0.5, variance ((0.25)^2 + (0.25)^2) / 2.
  foliationEstimators({30, 10}, d, f);
  EXPECT_NEAR(d, 0.0625, 1e-15);
  EXPECT_NEAR(f, 2.0 / 40.0, 1e-15);
}

TEST(StopWatch, IterationCapAndCancelFlag) {
  std::atomic<bool> cancel{false};
  StopCondition stop;
  stop.maxIterations = 10;
  stop.cancel = &cancel;
  const StopWatch w(stop);
  PlannerStatus why = PlannerStatus::Solved;
  EXPECT_FALSE(w.shouldStop(9, why));
  EXPECT_TRUE(w.shouldStop(10, why));
  EXPECT_EQ(why, PlannerStatus::IterationLimit);
  cancel = true;
  EXPECT_TRUE(w.shouldStop(0, why));
  EXPECT_EQ(why, PlannerStatus::Cancelled);
  StopCondition zero;
  zero.timeLimit = 0.0;
  EXPECT_TRUE(StopWatch(zero).shouldStop(0, why));
  EXPECT_EQ(why, PlannerStatus::TimeLimit);
}

}  // namespace
}  // namespace afford

namespace afford {
namespace {

TEST(SolveSettings, DefaultsAreValidAndEveryBadFieldIsNamed) {
  EXPECT_NO_THROW(validate(SolveSettings()));
  auto expectNamed = [](SolveSettings s, const std::string& word) {
    try {
      validate(s);
      ADD_FAILURE() << "accepted a setting that should name " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  SolveSettings s;
  s.planner = "";
  expectNamed(s, "planner");
  s = {};
  s.timeLimit = 0.0;
  expectNamed(s, "time limit");
  s.timeLimit = std::nan("");
  expectNamed(s, "time limit");
  s = {};
  s.threads = 0;
  expectNamed(s, "threads");
  s = {};
  s.maxIterations = -2;
  expectNamed(s, "max iterations");
  s = {};
  s.plannerParameters = {"range"};
  expectNamed(s, "'range'");
  s = {};
  s.optimizerParameters = {"=3"};
  expectNamed(s, "'=3'");
}

// The named builders give the same declarations as the positional aggregate.
TEST(Parameters, NamedBuildersMatchTheAggregate) {
  ParameterSet built;
  built.declare(ParameterSpec::real("range", 0.5, {0.0, 10.0}, "extension step"));
  built.declare(ParameterSpec::integer("max_nodes", 1000, {1, 1e6}, "roadmap size"));
  built.declare(ParameterSpec::boolean("leaf_tracking", true, "crossed foliation"));
  built.declare(ParameterSpec::choice("projector", "progressive",
                                      {"progressive", "dichotomy", "pointwise"}, "path projector"));
  const ParameterSet reference = sample();
  ASSERT_EQ(built.specs().size(), reference.specs().size());
  for (std::size_t k = 0; k < built.specs().size(); ++k) {
    const ParameterSpec &a = built.specs()[k], &b = reference.specs()[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.type, b.type) << a.name;
    EXPECT_EQ(a.defaultValue, b.defaultValue) << a.name;
    EXPECT_EQ(a.choices, b.choices) << a.name;
    EXPECT_EQ(a.help, b.help) << a.name;
    if (a.type == ParameterType::Int || a.type == ParameterType::Double) {
      EXPECT_EQ(a.minimum, b.minimum) << a.name;
      EXPECT_EQ(a.maximum, b.maximum) << a.name;
    }
  }
  // declare still checks what a builder made.
  ParameterSet bad;
  EXPECT_NE(messageOf([&] {
              bad.declare(ParameterSpec::real("step", 20.0, {0.0, 10.0}, "h"));
            }).find("'step'"),
            std::string::npos);
}

enum class Mode { Fast, Careful };

struct BoundSettings {
  double step = 0.25;
  int attempts = 4;
  std::int64_t budget = 5000;
  bool track = true;
  Mode mode = Mode::Careful;
};

ParameterBindings<BoundSettings> boundSettings() {
  ParameterBindings<BoundSettings> b;
  b.real(&BoundSettings::step, "step", {1e-3, 1.0}, "extension step")
      .integer(&BoundSettings::attempts, "attempts", {0, 100}, "tries")
      .integer(&BoundSettings::budget, "budget", {1, 1e9}, "nodes")
      .boolean(&BoundSettings::track, "track", "leaf tracking")
      .choice(&BoundSettings::mode, "mode", {{"fast", Mode::Fast}, {"careful", Mode::Careful}},
              "how");
  return b;
}

// Defaults come from the struct's initializers; read() gives back what was set, by name.
TEST(Parameters, BindingsDeclareTheStructDefaultsAndReadValuesBack) {
  const auto bindings = boundSettings();
  ParameterSet ps;
  for (const ParameterSpec& s : bindings.specs()) ps.declare(s);
  EXPECT_EQ(ps.getDouble("step"), 0.25);
  EXPECT_EQ(ps.getInt("attempts"), 4);
  EXPECT_EQ(ps.getInt("budget"), 5000);
  EXPECT_TRUE(ps.getBool("track"));
  EXPECT_EQ(ps.getChoice("mode"), "careful");
  EXPECT_EQ(ps.spec("mode").choices, (std::vector<std::string>{"fast", "careful"}));

  const BoundSettings defaults = bindings.read(ps);
  EXPECT_EQ(defaults.step, 0.25);
  EXPECT_EQ(defaults.attempts, 4);
  EXPECT_EQ(defaults.mode, Mode::Careful);

  ps.setFromAssignment("step=0.5");
  ps.setFromAssignment("attempts=7");
  ps.setFromAssignment("budget=12");
  ps.setFromAssignment("track=false");
  ps.setFromAssignment("mode=fast");
  const BoundSettings s = bindings.read(ps);
  EXPECT_EQ(s.step, 0.5);
  EXPECT_EQ(s.attempts, 7);
  EXPECT_EQ(s.budget, 12);
  EXPECT_FALSE(s.track);
  EXPECT_EQ(s.mode, Mode::Fast);

  // A set without the declarations: the missing name is reported.
  EXPECT_NE(messageOf([&] { bindings.read(ParameterSet()); }).find("'step'"), std::string::npos);
}

TEST(Parameters, ChoiceBindingWhoseDefaultIsNoChoiceIsRefused) {
  struct S {
    Mode mode = Mode::Careful;
  };
  ParameterBindings<S> b;
  EXPECT_THROW(b.choice(&S::mode, "mode", {{"fast", Mode::Fast}}, "how"), std::logic_error);
}

}  // namespace
}  // namespace afford
