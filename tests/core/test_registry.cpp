// The one registry template (core/registry.hpp) and the options check behind it (options.hpp): registration
// by the kName/kSummary/Options convention, names looked up at the caller's location with did-you-mean,
// settings applied, validate() called, and types built directly from options validated too.
#include <gmock/gmock.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Shape {
  virtual ~Shape() = default;
  virtual double area() const = 0;
};

struct Square final : Shape {
  static constexpr const char* kName = "square";
  static constexpr const char* kSummary = "a square of side `side`";
  struct Options {
    double side = 1.0;
    std::string unit = "m";
    static const OptionTable<Options>& table() {
      using T = OptionTable<Options>;
      static const T t = [] {
        T tab;
        tab.real("side", &Options::side, T::open(0), T::closed(100), "side length");
        tab.choice("unit", &Options::unit, {"m", "mm"}, "unit of the side");
        return tab;
      }();
      return t;
    }
  };
  explicit Square(Options o) : options(validated(std::move(o))) {}
  double area() const override { return options.side * options.side; }
  Options options;
};

struct Rectangle final : Shape {
  static constexpr const char* kName = "rectangle";
  static constexpr const char* kSummary = "a rectangle, wider than high";
  struct Options {
    double width = 2.0;
    double height = 1.0;
    int sides = 4;
    static const OptionTable<Options>& table() {
      using T = OptionTable<Options>;
      static const T t = [] {
        T tab;
        tab.real("width", &Options::width, T::open(0), T::closed(T::inf), "width");
        tab.real("height", &Options::height, T::open(0), T::closed(T::inf), "height");
        tab.integer("sides", &Options::sides, 4, 4, "always 4");
        return tab;
      }();
      return t;
    }
    void validate() const {  // a rule between options
      if (!(width > height))
        throw InputError({"option", 0, "width"}, format_number(width), "a rectangle here is wider than high", "width > height");
    }
  };
  explicit Rectangle(Options o) : options(validated(std::move(o))) {}
  double area() const override { return options.width * options.height; }
  Options options;
};

/// What a shape's kind lists beyond name, summary and options.
struct ShapeTraits {
  int corners = 0;
};
using ShapeRegistry = Registry<std::unique_ptr<Shape>, ShapeTraits>;

ShapeRegistry shapes() {
  ShapeRegistry r("shape");
  r.add<Square>({4});
  r.add<Rectangle>({4});
  return r;
}

Setting set(const std::string& key, const std::string& value, int line = 3) { return {key, value, {"shapes.yaml", line, key}}; }

InputError input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError({}, "", "");
}

TEST(Registry, ListsTheRegisteredTypesWithTheirOptionsAndExtra) {
  const ShapeRegistry r = shapes();
  EXPECT_EQ(r.kind(), "shape");
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(r.names(), "square, rectangle");
  EXPECT_EQ(r.name_list(), (std::vector<std::string>{"square", "rectangle"}));
  EXPECT_TRUE(r.contains("square"));
  EXPECT_FALSE(r.contains("circle"));
  const auto& sq = r.info("square");
  EXPECT_EQ(sq.summary, Square::kSummary);
  EXPECT_EQ(sq.extra.corners, 4);
  ASSERT_EQ(sq.options.size(), 2u);
  EXPECT_EQ(sq.options[0].name, "side");
  EXPECT_EQ(sq.options[0].default_value, "1");
  EXPECT_EQ(sq.options[0].allowed, "(0, 100]");
  EXPECT_EQ(sq.options[1].allowed, "m|mm");
  ASSERT_EQ(r.list().size(), 2u);
  EXPECT_EQ(r.list()[1].name, "rectangle");
}

TEST(Registry, ANameRegisteredTwiceIsALogicError) {
  ShapeRegistry r = shapes();
  EXPECT_THROW(r.add<Square>(), std::logic_error);
  EXPECT_THROW(r.add({"rectangle", "again", {}, {}}, [](const Settings&) { return std::unique_ptr<Shape>(); }),
               std::logic_error);
}

TEST(Registry, AnUnknownNameIsAnInputErrorAtTheCallersLocationWithDidYouMean) {
  const ShapeRegistry r = shapes();
  InputError e = input_error([&] { r.create("sqare", {}, {"study.yaml", 7, "entries[0].shape"}); });
  EXPECT_EQ(e.where().file, "study.yaml");
  EXPECT_EQ(e.where().line, 7);
  EXPECT_EQ(e.where().key, "entries[0].shape");
  EXPECT_EQ(e.value(), "sqare");
  EXPECT_EQ(e.allowed(), "square, rectangle");
  EXPECT_THAT(e.what(), HasSubstr("unknown shape; did you mean 'square'?"));
  e = input_error([&] { r.info("circle", {"command line", 0, "--shape"}); });
  EXPECT_EQ(e.where().key, "--shape");
  EXPECT_THAT(e.what(), Not(HasSubstr("did you mean")));
  // No location given: the error names the kind, not a flag.
  e = input_error([&] { r.create("circle"); });
  EXPECT_EQ(e.where().key, "shape");
  EXPECT_EQ(e.where().file, "");
  // The separator of the allowed names is the registry's.
  ShapeRegistry piped("shape", "|");
  piped.add<Square>();
  piped.add<Rectangle>();
  EXPECT_EQ(input_error([&] { piped.create("circle"); }).allowed(), "square|rectangle");
}

TEST(Registry, SettingsAreAppliedAndBadOnesNameTheirOwnLocation) {
  const ShapeRegistry r = shapes();
  EXPECT_DOUBLE_EQ(r.create("square")->area(), 1.0);  // the table's defaults
  EXPECT_DOUBLE_EQ(r.create("square", {set("side", "3")})->area(), 9.0);
  EXPECT_DOUBLE_EQ(r.create("rectangle", {set("width", "5"), set("height", "2")})->area(), 10.0);
  InputError e = input_error([&] { r.create("square", {set("side", "0", 4)}); });
  EXPECT_EQ(e.where().file, "shapes.yaml");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.where().key, "side");
  EXPECT_EQ(e.allowed(), "(0, 100]");
  e = input_error([&] { r.create("square", {set("sied", "2", 5)}); });
  EXPECT_EQ(e.where().line, 5);
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'side'?"));
  e = input_error([&] { r.create("square", {set("unit", "ft")}); });
  EXPECT_EQ(e.allowed(), "m|mm");
}

TEST(Registry, ValidateIsCalledForTheRulesBetweenOptions) {
  const ShapeRegistry r = shapes();
  const InputError e = input_error([&] { r.create("rectangle", {set("width", "1"), set("height", "2")}); });
  EXPECT_EQ(e.where().key, "width");
  EXPECT_EQ(e.allowed(), "width > height");
  EXPECT_EQ(options_from<Rectangle>({set("width", "3")}).width, 3.0);
  EXPECT_THROW(options_from<Rectangle>({set("width", "0.5")}), InputError);
}

TEST(Registry, ValueAndSharedProductsAreBuiltFromTheType) {
  Registry<std::shared_ptr<const Shape>> shared("shape");
  shared.add<Square>();
  EXPECT_DOUBLE_EQ(shared.create("square", {set("side", "2")})->area(), 4.0);
  Registry<Square> by_value("shape");
  by_value.add<Square>();
  EXPECT_DOUBLE_EQ(by_value.create("square", {set("side", "0.5")}).area(), 0.25);
}

TEST(Validated, ATypeBuiltDirectlyFromBadOptionsThrowsToo) {
  EXPECT_DOUBLE_EQ(Square(Square::Options{}).area(), 1.0);
  InputError e = input_error([] { static_cast<void>(Square(Square::Options{.side = -1})); });
  EXPECT_EQ(e.where().file, "option");
  EXPECT_EQ(e.where().key, "side");
  EXPECT_EQ(e.allowed(), "(0, 100]");
  EXPECT_THAT(e.what(), HasSubstr("-1"));
  e = input_error([] { static_cast<void>(Square(Square::Options{.side = 2, .unit = "ft"})); });
  EXPECT_EQ(e.where().key, "unit");
  EXPECT_THROW(static_cast<void>(Square(Square::Options{.side = std::numeric_limits<double>::quiet_NaN()})), InputError);
  EXPECT_THROW(static_cast<void>(Rectangle(Rectangle::Options{.width = 1, .height = 3})), InputError);     // validate()
  EXPECT_THROW(static_cast<void>(Rectangle(Rectangle::Options{.width = 3, .height = 1, .sides = 5})), InputError);  // the table
  EXPECT_DOUBLE_EQ(Rectangle(Rectangle::Options{.width = 3, .height = 1}).area(), 3.0);
  // +inf is a value of a range closed at inf, and survives the check.
  EXPECT_TRUE(std::isinf(Rectangle(Rectangle::Options{.width = OptionTable<Rectangle::Options>::inf}).options.width));
}

}  // namespace
}  // namespace pickopt
