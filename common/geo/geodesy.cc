#include "common/geo/geodesy.h"

#include <cmath>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include "absl/strings/str_cat.h"

namespace altpilot::geo {
namespace {

constexpr double kFalseEasting = 500000.0;
// Points farther than this from the origin are not a road map in one UTM zone.
constexpr double kMaxFrameExtentM = 2.0e6;

}  // namespace

absl::Status ValidateLatLon(const LatLon& ll, const std::string& what) {
  if (!std::isfinite(ll.lat) || !std::isfinite(ll.lon)) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": latitude/longitude must be finite numbers"));
  }
  if (std::abs(ll.lat) > 90.0 || std::abs(ll.lon) > 180.0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": (", ll.lat, ", ", ll.lon,
                                                   ") is outside lat [-90, 90], lon [-180, 180]"));
  }
  return absl::OkStatus();
}

MapProjection::MapProjection(int zone, const LatLon& origin)
    : zone_(zone), central_meridian_(6.0 * zone - 183.0), origin_(origin) {
  origin_en_ = Forward(origin);
}

absl::StatusOr<MapProjection> MapProjection::ForCenter(const LatLon& center) {
  if (auto s = ValidateLatLon(center, "map center"); !s.ok()) return s;
  if (std::abs(center.lat) >= 84.0) {
    return absl::InvalidArgumentError("map center is outside the UTM latitude band (|lat| < 84)");
  }
  const int zone = GeographicLib::UTMUPS::StandardZone(center.lat, center.lon);
  return MapProjection(zone, center);
}

absl::StatusOr<MapProjection> MapProjection::FromZoneAndOrigin(int zone, const LatLon& origin) {
  if (zone < 1 || zone > 60) return absl::InvalidArgumentError(absl::StrCat("UTM zone ", zone, " is not in [1, 60]"));
  if (auto s = ValidateLatLon(origin, "map origin"); !s.ok()) return s;
  return MapProjection(zone, origin);
}

Eigen::Vector2d MapProjection::Forward(const LatLon& ll) const {
  double x = 0, y = 0;
  GeographicLib::TransverseMercator::UTM().Forward(central_meridian_, ll.lat, ll.lon, x, y);
  return {x + kFalseEasting, y};
}

Eigen::Vector2d MapProjection::ToMap(const LatLon& ll) const { return Forward(ll) - origin_en_; }

LatLon MapProjection::ToLatLon(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d en = xy + origin_en_;
  LatLon ll;
  GeographicLib::TransverseMercator::UTM().Reverse(central_meridian_, en.x() - kFalseEasting, en.y(), ll.lat,
                                                   ll.lon);
  return ll;
}

absl::StatusOr<Eigen::Vector2d> MapProjection::ToMapChecked(const LatLon& ll) const {
  if (auto s = ValidateLatLon(ll); !s.ok()) return s;
  Eigen::Vector2d xy = ToMap(ll);
  if (!xy.allFinite() || xy.norm() > kMaxFrameExtentM) {
    return absl::OutOfRangeError(absl::StrCat("position (", ll.lat, ", ", ll.lon, ") is too far from the map (origin ",
                                              origin_.lat, ", ", origin_.lon, ")"));
  }
  return xy;
}

absl::StatusOr<LatLon> MapProjection::ToLatLonChecked(const Eigen::Vector2d& xy) const {
  if (!xy.allFinite()) return absl::InvalidArgumentError("map position must be finite numbers");
  if (xy.norm() > kMaxFrameExtentM) {
    return absl::OutOfRangeError(absl::StrCat("map position (", xy.x(), ", ", xy.y(), ") is more than ",
                                              kMaxFrameExtentM / 1000, " km from the map origin"));
  }
  return ToLatLon(xy);
}

std::string MapProjection::ZoneLabel() const { return absl::StrCat(zone_, northern() ? "N" : "S"); }

double GeodesicDistanceM(const LatLon& a, const LatLon& b) {
  double distance = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat, a.lon, b.lat, b.lon, distance);
  return distance;
}

}  // namespace altpilot::geo
