#include "services/goal_gateway/goal_resolver.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/match.h"

namespace altpilot::goal_gateway {
namespace {

// A walk to a place off the road may join a footway this far from it.
constexpr double kFootwayEntryM = 40.0;

bool Finite(const geo::LatLon& ll) { return std::isfinite(ll.lat) && std::isfinite(ll.lon); }

absl::Status CheckLatLon(const geo::LatLon& ll, const char* what) {
  if (!Finite(ll) || std::abs(ll.lat) > 90 || std::abs(ll.lon) > 180) {
    return absl::InvalidArgumentError(absl::StrFormat("%s (%g, %g) is not a latitude/longitude in degrees", what,
                                                      ll.lat, ll.lon));
  }
  return absl::OkStatus();
}

std::string Describe(const std::vector<Candidate>& c, size_t n) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < std::min(n, c.size()); ++i) {
    parts.push_back(absl::StrFormat("'%s' (%.2f)", c[i].landmark.tag, c[i].score));
  }
  return parts.empty() ? "none" : absl::StrJoin(parts, ", ");
}

// Candidates for the answer: one per kind of place first (best score, then shortest route), then
// the rest, so five benches do not hide the picnic table an app should offer.
// `seen`: kinds already offered (the chosen landmark's).
std::vector<Candidate> Diverse(std::vector<Candidate> all, size_t n, std::set<std::string> seen = {}) {
  std::stable_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    if (a.score != b.score) return a.score > b.score;
    const double ra = a.route_m < 0 ? 1e18 : a.route_m, rb = b.route_m < 0 ? 1e18 : b.route_m;
    return ra < rb;
  });
  std::vector<Candidate> out, rest;
  for (auto& c : all) (seen.insert(c.landmark.tag).second ? out : rest).push_back(std::move(c));
  for (auto& c : rest) out.push_back(std::move(c));
  if (out.size() > n) out.resize(n);
  return out;
}

}  // namespace

absl::Status ValidateResolverOptions(const ResolverOptions& o) {
  if (o.search_k <= 0 || o.search_k > 10000) return absl::InvalidArgumentError("search_k must be in [1, 10000]");
  if (!(o.min_score >= 0 && o.min_score <= 1)) return absl::InvalidArgumentError("min_score must be in [0, 1]");
  if (!(o.intent_min_score >= o.min_score && o.intent_min_score <= 1)) {
    return absl::InvalidArgumentError("intent_min_score must be in [min_score, 1]");
  }
  if (!(o.fallback_min_score >= o.min_score && o.fallback_min_score <= 1)) {
    return absl::InvalidArgumentError("fallback_min_score must be in [min_score, 1]");
  }
  if (!(o.tie_margin >= 0 && o.tie_margin <= 1)) return absl::InvalidArgumentError("tie_margin must be in [0, 1]");
  if (!(o.ambiguity_margin >= 0 && o.ambiguity_margin <= 1)) {
    return absl::InvalidArgumentError("ambiguity_margin must be in [0, 1]");
  }
  if (!(o.same_kind_similarity >= 0 && o.same_kind_similarity <= 1)) {
    return absl::InvalidArgumentError("same_kind_similarity must be in [0, 1]");
  }
  if (o.max_candidates <= 0 || o.max_route_checks <= 0) {
    return absl::InvalidArgumentError("max_candidates and max_route_checks must be > 0");
  }
  if (!(o.max_snap_m > 0)) return absl::InvalidArgumentError("max_snap_m must be > 0");
  if (!(o.max_walk_m >= o.max_snap_m && o.max_walk_m <= 100000)) {
    return absl::InvalidArgumentError("max_walk_m must be in [max_snap_m, 100000]");
  }
  if (o.max_text_chars == 0) return absl::InvalidArgumentError("max_text_chars must be > 0");
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<GoalResolver>> GoalResolver::Create(GoalWorld* world, const GoalTextParser* parser,
                                                                   const ResolverOptions& options) {
  if (world == nullptr || parser == nullptr) return absl::InvalidArgumentError("GoalResolver needs a world and a parser");
  if (auto s = ValidateResolverOptions(options); !s.ok()) return s;
  return std::unique_ptr<GoalResolver>(new GoalResolver(world, parser, options));
}

absl::StatusOr<std::shared_ptr<const planner::RoutePlanner>> GoalResolver::Planner(
    const std::shared_ptr<const map::RoadMap>& m) const {
  absl::MutexLock lock(&mu_);
  if (planned_map_ != m) {
    planner::RoutePlannerOptions o;
    o.uturn_at_dead_ends = false;  // as the planner service: the car drives forward only
    auto p = planner::RoutePlanner::Create(m, o);
    if (!p.ok()) return p.status();
    planner_ = std::make_shared<const planner::RoutePlanner>(std::move(*p));
    planned_map_ = m;
  }
  return planner_;
}

double GoalResolver::RouteLength(const planner::RoutePlanner& planner, const map::RoadMap& m,
                                 const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const auto rp = m.index().Nearest(from, options_.max_snap_m);
  if (!rp) return -1;
  double best = -1;
  // The rider's heading is unknown: either way along the road.
  for (double heading : {rp->heading, rp->heading + M_PI}) {
    auto route = planner.PlanRoute(geo::Pose2(rp->point, heading), to);
    if (route.ok() && (best < 0 || route->length_m < best)) best = route->length_m;
  }
  return best;
}

absl::StatusOr<Resolution> GoalResolver::ResolvePoint(const Eigen::Vector2d& xy, const map::RoadMap& m,
                                                      Resolution r) const {
  if (!xy.allFinite()) return absl::InvalidArgumentError("the goal point is not finite");
  const auto rp = m.index().Nearest(xy);
  if (!rp) return absl::FailedPreconditionError("the loaded map has no roads");
  if (rp->distance_m > options_.max_snap_m) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "the goal is %.0f m from the nearest road (at most %.0f m): pick a point on or next to a road", rp->distance_m,
        options_.max_snap_m));
  }
  r.goal_xy = xy;
  r.goal_on_road = rp->point;
  r.goal_snap_m = rp->distance_m;
  r.goal_latlon = m.projection().ToLatLon(xy);
  return r;
}

absl::StatusOr<Resolution> GoalResolver::Resolve(const GoalRequest& q) const {
  const int kinds = (q.text.empty() ? 0 : 1) + (q.latlon ? 1 : 0) + (q.xy ? 1 : 0);
  if (q.landmark_id.empty() ? kinds != 1 : (q.latlon || q.xy)) {
    return absl::InvalidArgumentError(
        "give exactly one goal: text, lat+lon, x+y (a map click), or landmark_id (optionally with its text)");
  }
  if (q.from) {
    if (auto s = CheckLatLon(*q.from, "from"); !s.ok()) return s;
  }
  auto m = world_->Map();
  if (!m.ok()) return m.status();
  const map::RoadMap& road = **m;
  Resolution r;
  r.map = *m;
  if (q.latlon) {
    if (auto s = CheckLatLon(*q.latlon, "the goal"); !s.ok()) return s;
    const auto& box = road.stats().bbox;
    if (q.latlon->lat < box.min.lat - 0.01 || q.latlon->lat > box.max.lat + 0.01 || q.latlon->lon < box.min.lon - 0.01 ||
        q.latlon->lon > box.max.lon + 0.01) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "the goal (%.6f, %.6f) is off the loaded map (%s: lat %.4f..%.4f, lon %.4f..%.4f)", q.latlon->lat,
          q.latlon->lon, road.path(), box.min.lat, box.max.lat, box.min.lon, box.max.lon));
    }
    r.kind = GoalKind::kLatLon;
    r.backend = "latlon";
    return ResolvePoint(road.projection().ToMap(*q.latlon), road, std::move(r));
  }
  if (q.xy) {
    r.kind = GoalKind::kXy;
    r.backend = "xy";
    return ResolvePoint(*q.xy, road, std::move(r));
  }
  return ResolveText(q, *m);
}

absl::StatusOr<Resolution> GoalResolver::ResolveText(const GoalRequest& q,
                                                     const std::shared_ptr<const map::RoadMap>& m) const {
  const map::RoadMap& road = *m;
  Resolution r;
  r.map = m;
  r.kind = GoalKind::kLandmark;
  std::vector<Candidate> pool;
  if (!q.landmark_id.empty()) {
    auto l = world_->Get(q.landmark_id);
    if (!l.ok()) return l.status();
    r.description = q.text.empty() ? l->tag : q.text;
    r.backend = "landmark_id";
    pool.push_back(Candidate{*l, road.projection().ToMap(l->position), 1.0f, -1.0});
  } else {
    if (q.text.size() > options_.max_text_chars) {
      return absl::InvalidArgumentError(absl::StrCat("the request is ", q.text.size(), " characters; at most ",
                                                     options_.max_text_chars, " are accepted"));
    }
    auto parsed = parser_->Parse(q.text);
    if (!parsed.ok()) return parsed.status();
    r.description = parsed->description;
    r.backend = parsed->backend;
    r.rule = parsed->rule;
    const auto search = [&](const std::string& description) -> absl::Status {
      auto hits = world_->Search(description, options_.search_k);
      if (!hits.ok()) return hits.status();
      pool.clear();
      for (const auto& h : *hits) {
        pool.push_back(Candidate{h.landmark, road.projection().ToMap(h.landmark.position), h.score, -1.0});
      }
      return absl::OkStatus();
    };
    float floor = options_.min_score;
    const auto matched = [&] { return !pool.empty() && pool.front().score >= floor; };
    if (auto s = search(r.description); !s.ok()) return s;
    if (absl::StartsWith(r.rule, "intent:") || parsed->names_kind) {
      // A recognized need, or a kind named outright: its own kind, or one that means nearly the same.
      const auto own_kind = [&](const std::string& kind) {
        return !pool.empty() && (pool.front().landmark.tag == kind || pool.front().score >= options_.intent_min_score);
      };
      if (!own_kind(r.description)) {
        // The kinds that also meet the need, each only as itself (a clinic for a doctor).
        std::vector<Candidate> first = pool;
        bool found = false;
        for (const std::string& kind : parsed->alternatives) {
          if (auto s = search(kind); !s.ok()) return s;
          if (!pool.empty() && pool.front().landmark.tag == kind) {
            r.rule = absl::StrCat(r.rule, "; no '", r.description, "' on the map, '", kind, "' stands in");
            r.description = kind;
            found = true;
            break;
          }
        }
        if (!found) {
          return absl::NotFoundError(absl::StrFormat(
              "'%s' (asked: '%s') is what the request needs, and the map has none%s; the closest kinds are %s, "
              "below the %.2f another kind needs",
              r.description, q.text,
              parsed->alternatives.empty()
                  ? ""
                  : absl::StrCat(" (nor '", absl::StrJoin(parsed->alternatives, "', '"), "')"),
              Describe(Diverse(first, 3), 3), options_.intent_min_score));
        }
      }
    } else if (!matched()) {
      floor = options_.fallback_min_score;
      // The description matches nothing: another word group of the request may ("pull over at
      // the next traffic lights": the description "pull", then "traffic lights").
      std::vector<Candidate> first = pool;
      for (const std::string& alt : parsed->alternatives) {
        if (auto s = search(alt); !s.ok()) return s;
        if (matched()) {
          r.rule = absl::StrCat(r.rule, "; '", r.description, "' matched nothing, '", alt, "' did");
          r.description = alt;
          break;
        }
      }
      if (!matched()) {
        return absl::NotFoundError(absl::StrFormat(
            "no landmark matches '%s' (asked: '%s'%s); the closest are %s, all below the match threshold %.2f",
            r.description, q.text,
            parsed->alternatives.empty() ? ""
                                         : absl::StrCat("; also tried '", absl::StrJoin(parsed->alternatives, "', '"),
                                                        "'"),
            Describe(Diverse(first, 3), 3), options_.min_score));
      }
    }
  }

  // How far each landmark is from the drivable road. One too far to walk is not a goal; when the
  // best match is that far, so is its whole kind: the rider hears so instead of getting another.
  for (auto& c : pool) {
    const auto rp = road.index().Nearest(c.xy);
    c.off_road_m = rp ? rp->distance_m : 1e18;
  }
  std::vector<Candidate> reachable;
  for (const auto& c : pool) {
    if (c.off_road_m <= options_.max_walk_m) reachable.push_back(c);
  }
  const std::string& best_kind = pool.front().landmark.tag;
  if (std::none_of(reachable.begin(), reachable.end(),
                   [&](const Candidate& c) { return c.landmark.tag == best_kind; })) {
    double nearest = 1e18;
    for (const auto& c : pool) {
      if (c.landmark.tag == best_kind) nearest = std::min(nearest, c.off_road_m);
    }
    return absl::NotFoundError(absl::StrFormat(
        "the best match for '%s' is '%s' (%.2f), but the nearest one is %.0f m from any road (at most %.0f m "
        "is walked)%s",
        r.description, best_kind, pool.front().score, nearest, options_.max_walk_m,
        reachable.empty() ? std::string()
                          : absl::StrFormat("; the best within reach is '%s' (%.2f)", reachable.front().landmark.tag,
                                            reachable.front().score)));
  }
  // Among near-ties, one beside a road before one far from it (a bench in a field, another at
  // the curb): the farther the walk, the later.
  {
    const float top = reachable.front().score;
    const auto walk_rank = [&](const Candidate& c) {
      return c.off_road_m > options_.max_snap_m ? c.off_road_m : 0.0;
    };
    auto tie_end = std::find_if(reachable.begin(), reachable.end(),
                                [&](const Candidate& c) { return c.score < top - options_.tie_margin; });
    std::stable_sort(reachable.begin(), tie_end,
                     [&](const Candidate& a, const Candidate& b) { return walk_rank(a) < walk_rank(b); });
  }

  // Near-ties compete on route distance from the rider.
  float best = 0.0f;
  for (const auto& c : reachable) best = std::max(best, c.score);
  size_t chosen = 0;
  if (q.from) {
    auto planner = Planner(m);
    if (!planner.ok()) return planner.status();
    const Eigen::Vector2d from = road.projection().ToMap(*q.from);
    double best_route = -1;
    int checks = 0;
    for (size_t i = 0; i < reachable.size() && checks < options_.max_route_checks; ++i) {
      if (reachable[i].score < best - options_.tie_margin) break;
      ++checks;
      reachable[i].route_m = RouteLength(**planner, road, from, reachable[i].xy);
      if (reachable[i].route_m >= 0 && (best_route < 0 || reachable[i].route_m < best_route)) {
        best_route = reachable[i].route_m;
        chosen = i;
      }
    }
    r.note = best_route < 0 ? "no route from the rider's position to any of the best matches: chose the best score"
                            : absl::StrFormat("the nearest by route of %d equally good matches (%.0f m)", checks, best_route);
  }
  r.landmark = reachable[chosen];

  // Ambiguity: another kind of place scores about as well as the chosen one, and it is another
  // kind by meaning, not only by name.
  std::set<std::string> same_kind;
  for (const auto& c : reachable) {
    const std::string& chosen_tag = r.landmark->landmark.tag;
    if (c.landmark.tag == chosen_tag || same_kind.count(c.landmark.tag)) continue;
    if (c.score < r.landmark->score - options_.ambiguity_margin) break;
    auto alike = world_->KindSimilarity(chosen_tag, c.landmark.tag, options_.search_k);
    if (alike.ok() && *alike >= options_.same_kind_similarity) {
      same_kind.insert(c.landmark.tag);
      continue;
    }
    r.ambiguous = true;
    r.note = absl::StrFormat("'%s' (%.2f) and '%s' (%.2f) are too close to call: ask the rider which one", chosen_tag,
                             r.landmark->score, c.landmark.tag, c.score);
    break;
  }
  if (!r.ambiguous && !same_kind.empty()) {
    const std::string alike = absl::StrFormat("'%s' and '%s' are the same kind of place", r.landmark->landmark.tag,
                                              absl::StrJoin(same_kind, "', '"));
    r.note = r.note.empty() ? alike : r.note + "; " + alike;
  }
  std::vector<Candidate> others;
  for (size_t i = 0; i < reachable.size(); ++i) {
    if (i != chosen) others.push_back(reachable[i]);
  }
  r.candidates.push_back(*r.landmark);
  for (auto& c : Diverse(std::move(others), static_cast<size_t>(options_.max_candidates - 1), {r.landmark->landmark.tag})) {
    r.candidates.push_back(std::move(c));
  }
  // The goal is the landmark; the car stops on the road beside it.
  const auto rp = road.index().Nearest(r.landmark->xy);
  if (!rp) return absl::FailedPreconditionError("the loaded map has no roads");
  r.goal_xy = r.landmark->xy;
  r.goal_on_road = rp->point;
  r.goal_snap_m = rp->distance_m;
  r.goal_latlon = r.landmark->landmark.position;
  r.dropoff = Dropoff{rp->point, road.projection().ToLatLon(rp->point), rp->distance_m, "straight line"};
  if (rp->distance_m > options_.max_snap_m) {
    // Off the road: where the walk along the map's footways, paths and streets meets the road
    // (the straight line may cross a fence, a river or a building), when there is one.
    std::string walk;
    if (auto w = road.walks().WalkToRoad(r.landmark->xy, kFootwayEntryM, options_.max_walk_m)) {
      r.dropoff = Dropoff{w->road_point, road.projection().ToLatLon(w->road_point), w->walk_m, "footway"};
      r.goal_xy = w->road_point;  // where the car goes
      r.goal_on_road = w->road_point;
      r.goal_snap_m = 0.0;
      walk = absl::StrFormat(
          "'%s' is %.0f m from the nearest road: the car stops where the footway to it meets the road (a %.0f m "
          "walk)",
          r.landmark->landmark.tag, rp->distance_m, w->walk_m);
    } else {
      walk = absl::StrFormat(
          "'%s' is %.0f m from the nearest road: the car stops at the road point nearest to it (a %.0f m walk, "
          "straight line: no footway near it on the map)",
          r.landmark->landmark.tag, rp->distance_m, rp->distance_m);
    }
    r.note = r.note.empty() ? walk : r.note + "; " + walk;
  }
  return r;
}

}  // namespace altpilot::goal_gateway
