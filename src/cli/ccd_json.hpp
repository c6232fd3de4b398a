#pragma once
// The JSON answer of a CCD query as FORMATS.md specifies it for `cdist ccd`, shared by
// `cdist ccd` and `cdist ccd-robot` (which appends its own keys after these).

#include <cdist/ccd/ccd.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace cdist::cli {

/// The JSON text of a result on one line. Names from the input (links, obstacles: file
/// paths) need not be valid UTF-8; their invalid bytes become U+FFFD rather than an
/// exception (which ended the command as an internal failure).
inline std::string jsonText(const nlohmann::ordered_json& j) {
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

/// [x, y, z].
inline nlohmann::ordered_json vecJson(const Vec3& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

/// collides, toc (null when free), status, iterations, distance_calls, point_a, point_b,
/// normal, seconds — in that order — from any result with those members (CcdResult,
/// RobotCcdResult).
template <class Result>
nlohmann::ordered_json ccdResultJson(const Result& r) {
  nlohmann::ordered_json out;
  out["collides"] = r.collides;
  out["toc"] = r.status == ccd::CcdStatus::Free ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.toc);
  out["status"] = ccd::toString(r.status);
  out["iterations"] = r.iterations;
  out["distance_calls"] = r.distance_calls;
  out["point_a"] = vecJson(r.point_a);
  out["point_b"] = vecJson(r.point_b);
  out["normal"] = vecJson(r.normal);
  out["seconds"] = r.seconds;
  return out;
}

}  // namespace cdist::cli
