#include "drlf/render/camera_file.h"

#include "drlf/util/error.h"

namespace drlf {

DesiredCamera ReadDesiredCamera(const JsonReader& in, const Json& j, const std::string& where,
                                const std::vector<std::string>& also_known) {
  in.RequireObject(j, where);
  std::vector<std::string> known = {"P", "K", "R", "t", "width", "height"};
  known.insert(known.end(), also_known.begin(), also_known.end());
  in.WarnUnknownKeys(j, where, known);
  const Projection projection = in.ReadProjection(j, where);
  const int width =
      in.Integer(in.Member(j, "width", where), JsonPath(where, "width"), 1, kMaxImageSide);
  const int height =
      in.Integer(in.Member(j, "height", where), JsonPath(where, "height"), 1, kMaxImageSide);
  return DesiredCamera(projection, width, height);
}

DesiredCamera ReadCameraFile(const std::filesystem::path& file) {
  const Json j = ReadJsonFile(file);
  const JsonReader in(file.string());
  if (!j.is_object()) in.Fail("", "expected an object {\"P\": ..., \"width\": W, \"height\": H}");
  return ReadDesiredCamera(in, j, "");
}

Json DesiredCameraToJson(const DesiredCamera& camera) {
  Json j = Json::object();
  j["P"] = JsonFromMat34(camera.projection().pixel_from_world());
  j["width"] = camera.width();
  j["height"] = camera.height();
  return j;
}

}  // namespace drlf
