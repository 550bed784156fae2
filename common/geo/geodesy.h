#ifndef ALTPILOT_COMMON_GEO_GEODESY_H_
#define ALTPILOT_COMMON_GEO_GEODESY_H_

#include <string>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace altpilot::geo {

// WGS84 degrees.
struct LatLon {
  double lat = 0.0;
  double lon = 0.0;
};

// Validates a WGS84 coordinate: finite, |lat| <= 90 (UTM needs |lat| < 84 for zones; the frame
// itself accepts up to the poles' neighbourhood as transverse Mercator does), |lon| <= 180.
absl::Status ValidateLatLon(const LatLon& ll, const std::string& what = "position");

// The WGS84 geodesic distance between two coordinates, meters (GeographicLib::Geodesic).
double GeodesicDistanceM(const LatLon& a, const LatLon& b);

// The map frame: transverse Mercator of one UTM zone (k0 = 0.9996, central meridian of the zone),
// easting/northing shifted so that `origin` maps to (0, 0). The northing has no southern false
// northing, so a frame that spans the equator stays continuous. x = east, y = north, meters.
//
// The zone is picked from the map's center (UTMUPS::StandardZone) and stored with the map, so
// every service that loads the same map agrees on the frame.
class MapProjection {
 public:
  // Frame for a map centered at `center` (the origin of the frame).
  static absl::StatusOr<MapProjection> ForCenter(const LatLon& center);
  // Rebuilds a frame from its stored parameters (zone, origin).
  static absl::StatusOr<MapProjection> FromZoneAndOrigin(int zone, const LatLon& origin);

  Eigen::Vector2d ToMap(const LatLon& ll) const;
  LatLon ToLatLon(const Eigen::Vector2d& xy) const;
  // Checked variants for request data.
  absl::StatusOr<Eigen::Vector2d> ToMapChecked(const LatLon& ll) const;
  absl::StatusOr<LatLon> ToLatLonChecked(const Eigen::Vector2d& xy) const;

  int zone() const { return zone_; }
  bool northern() const { return origin_.lat >= 0; }
  const LatLon& origin() const { return origin_; }
  double origin_easting() const { return origin_en_.x(); }
  double origin_northing() const { return origin_en_.y(); }
  // "33N" style label.
  std::string ZoneLabel() const;

 private:
  MapProjection(int zone, const LatLon& origin);
  Eigen::Vector2d Forward(const LatLon& ll) const;

  int zone_ = 0;
  double central_meridian_ = 0.0;
  LatLon origin_;
  Eigen::Vector2d origin_en_ = Eigen::Vector2d::Zero();
};

}  // namespace altpilot::geo

#endif  // ALTPILOT_COMMON_GEO_GEODESY_H_
