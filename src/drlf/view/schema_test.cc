// The schema's members (view/schema.h): every scalar row of a view names the member it sets, and
// through it alone the view file writes and reads the field under the row's path.
#include "drlf/view/schema.h"

#include <gtest/gtest.h>

#include <set>

#include "drlf/view/view.h"
#include "drlf/view/view_file.h"

namespace drlf {
namespace {

// Scalar rows that are not one member: the payload of a focus alternative (choosing the row is
// choosing the alternative), the shape (an alternative of the image file), and the flag that
// reads a plane set's range as disparities (it moves the range to another key).
const std::set<std::string_view> kStructural = {"focus.depth", "focus.disparity", "aperture.shape",
                                                "focus.disparities"};

bool IsScalar(FieldKind k) {
  return k == FieldKind::kNumber || k == FieldKind::kInteger || k == FieldKind::kEnum ||
         k == FieldKind::kFlag;
}

// A view that has a place for the row's member: a plane set for the focus' options.
View ViewFor(const SchemaField& f) {
  View v;
  if (f.path.starts_with("focus.")) v.focus = FocusPlaneSet{};
  return v;
}

// A value in range that is not the default's: inside the widget's range where the row has one,
// else just above the spec's lower bound; another canonical name of an enum; the other flag.
Json OtherValue(const SchemaField& f, const View& defaults) {
  const std::optional<Json> current = f.member.get(defaults);
  switch (f.kind) {
    case FieldKind::kEnum:
      for (const std::string& name : f.names) {  // a canonical one (an alias reads back as it)
        View probe = defaults;
        f.member.set(probe, Json(name));
        if (f.member.get(probe) == Json(name) && current != Json(name)) return Json(name);
      }
      break;
    case FieldKind::kFlag: return Json(!(current && current->get<bool>()));
    case FieldKind::kInteger: {
      const double lo = f.spec->range.lo + (f.spec->range.lo_open ? 1 : 0);
      const int v = static_cast<int>(lo) + 2;
      return Json(current && *current == Json(v) ? v + 1 : v);
    }
    case FieldKind::kNumber: {
      const double x =
          f.has_widget() ? 0.37 * f.widget_lo + 0.63 * f.widget_hi : f.spec->range.lo + 1.25;
      return Json(x);
    }
    default: break;
  }
  ADD_FAILURE() << f.path << ": no other value";
  return Json();
}

TEST(Schema, EveryScalarRowOfAViewNamesItsMember) {
  int members = 0;
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!IsScalar(f.kind) || kStructural.count(f.path)) continue;
    EXPECT_TRUE(f.member) << f.path << " is a scalar: its row should name its member";
    members += bool(f.member);
  }
  EXPECT_GE(members, 14);
  for (const SchemaField& f : SchemaFields(Schema::kDepth))
    EXPECT_FALSE(f.member) << f.path << ": the depth options are not a view";
}

TEST(Schema, AMemberGoesThroughAViewFileUnderItsPath) {
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!f.member) continue;
    SCOPED_TRACE(std::string(f.path));
    View v = ViewFor(f);
    const Json value = OtherValue(f, v);
    ASSERT_TRUE(f.member.set(v, value));
    ASSERT_TRUE(f.member.get(v).has_value());
    EXPECT_EQ(*f.member.get(v), value);
    ASSERT_NO_THROW(ValidateView(v));

    // Written under the row's path, read back to the same view.
    const Json file = Json::parse(ViewToJson(v, {}).dump());
    const Json* node = &file;
    for (size_t start = 0, dot = 0; dot != std::string_view::npos; start = dot + 1) {
      dot = f.path.find('.', start);
      const std::string key(
          f.path.substr(start, dot == std::string_view::npos ? dot : dot - start));
      ASSERT_TRUE(node->contains(key)) << file.dump();
      node = &(*node)[key];
    }
    EXPECT_EQ(*node, value);
    EXPECT_EQ(ViewFromJson(JsonReader("test"), file, {}), v);
  }
}

TEST(Schema, AMemberRefusesAValueOfTheWrongTypeNamingItsPath) {
  for (const SchemaField& f : SchemaFields(Schema::kView)) {
    if (!f.member) continue;
    View v = ViewFor(f);
    const Json wrong = f.kind == FieldKind::kFlag ? Json("yes") : Json::array({1, 2});
    try {
      f.member.set(v, wrong);
      ADD_FAILURE() << f.path << " took " << wrong.dump();
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), f.path);
    }
  }
}

TEST(Schema, APlaneSetsMemberHasNoPlaceUnderAnotherFocus) {
  const SchemaField& keep = Field(Schema::kView, "focus.keep");
  View v;  // the default focus
  EXPECT_FALSE(keep.member.set(v, Json(0.7)));
  EXPECT_FALSE(keep.member.get(v).has_value());
  EXPECT_EQ(v, View());
}

TEST(Schema, NumbersTakeInfinityAndNaNAsNamesSoTheRangeCheckRefusesThem) {
  const SchemaField& size = Field(Schema::kView, "aperture.size");
  View v;
  ASSERT_TRUE(size.member.set(v, Json("NaN")));
  EXPECT_TRUE(std::isnan(v.aperture.size));
  ASSERT_TRUE(size.member.set(v, Json("inf")));
  EXPECT_TRUE(std::isinf(v.aperture.size));
  EXPECT_THROW(ValidateView(v), ParameterError);
  // A field at its default that files leave out: not written.
  EXPECT_FALSE(Field(Schema::kView, "aperture.aspect").member.get(View()).has_value());
  EXPECT_FALSE(Field(Schema::kView, "data_cameras.focal_scale").member.get(View()).has_value());
}

}  // namespace
}  // namespace drlf
