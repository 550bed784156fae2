#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_TESTING_ACCURACY_TABLES_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_TESTING_ACCURACY_TABLES_H_

#include <set>
#include <string>
#include <vector>

#include "services/map/testing/osm_fixtures.h"

// The requests of goal_language_accuracy_test and the landmark kinds of its map.
namespace altpilot::goal_gateway::testing {

// OSM tags of one node per landmark kind: the needs of the tables and their look-alikes (street
// furniture, mailbox next to post office, car wash next to gas station, park next to parking lot).
const std::vector<map::testing::Tags>& FixtureKinds();

struct Request {
  std::string text;
  std::set<std::string> accept;  // landmark tags that satisfy it
};

// The table the intent lexicon was written against.
const std::vector<Request>& MainTable();

// Written after the lexicon was frozen: phrasings it was not tuned for. Misses stay misses.
const std::vector<Request>& HeldOutTable();

// Places named in other words than their tag, with no intent behind them (written with the
// held-out table): the phrase rule's scores, for choosing a no-match threshold.
const std::vector<Request>& OtherWordsTable();

// Requests that name nothing on any map.
const std::vector<std::string>& NothingRequests();

}  // namespace altpilot::goal_gateway::testing

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_TESTING_ACCURACY_TABLES_H_
