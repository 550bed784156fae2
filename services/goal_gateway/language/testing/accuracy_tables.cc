#include "services/goal_gateway/language/testing/accuracy_tables.h"

namespace altpilot::goal_gateway::testing {

const std::vector<map::testing::Tags>& FixtureKinds() {
  static const std::vector<map::testing::Tags> kinds = {
      {{"amenity", "bench"}},         {{"amenity", "atm"}},
      {{"amenity", "bank"}},          {{"amenity", "bureau_de_change"}},
      {{"amenity", "cafe"}},          {{"amenity", "restaurant"}},
      {{"amenity", "fast_food"}},     {{"amenity", "ice_cream"}},
      {{"amenity", "bar"}},           {{"amenity", "pub"}},
      {{"shop", "alcohol"}},          {{"amenity", "fuel"}},
      {{"amenity", "charging_station"}}, {{"amenity", "car_wash"}},
      {{"shop", "car_repair"}},       {{"amenity", "parking"}},
      {{"amenity", "pharmacy"}},      {{"amenity", "hospital"}},
      {{"amenity", "doctors"}},       {{"amenity", "dentist"}},
      {{"amenity", "veterinary"}},    {{"amenity", "library"}},
      {{"shop", "books"}},            {{"amenity", "post_office"}},
      {{"amenity", "post_box"}},      {{"amenity", "toilets"}},
      {{"amenity", "police"}},        {{"amenity", "fire_station"}},
      {{"tourism", "hotel"}},         {{"leisure", "fitness_centre"}},
      {{"leisure", "swimming_pool"}}, {{"shop", "laundry"}},
      {{"shop", "supermarket"}},      {{"shop", "convenience"}},
      {{"shop", "bakery"}},           {{"shop", "florist"}},
      {{"shop", "hairdresser"}},      {{"shop", "clothes"}},
      {{"amenity", "cinema"}},        {{"amenity", "place_of_worship"}},
      {{"railway", "station"}},       {{"highway", "bus_stop"}},
      {{"amenity", "taxi"}},          {{"tourism", "museum"}},
      {{"tourism", "viewpoint"}},     {{"leisure", "playground"}},
      {{"leisure", "park"}},          {{"amenity", "waste_basket"}},
      {{"shop", "hardware"}},         {{"shop", "pet"}},
      {{"amenity", "drinking_water"}}, {{"amenity", "fountain"}},
      {{"tourism", "artwork"}, {"artwork_type", "statue"}},
      {{"natural", "tree"}},          {{"highway", "street_lamp"}},
      {{"highway", "crossing"}},      {{"highway", "traffic_signals"}},
      {{"highway", "stop"}},          {{"emergency", "fire_hydrant"}},
      {{"amenity", "school"}},        {{"amenity", "recycling"}},
  };
  return kinds;
}

const std::vector<Request>& MainTable() {
  static const std::vector<Request> table = {
      {"take me somewhere I can sit", {"bench"}},
      {"I need to take out some cash", {"atm", "bank"}},
      {"I'm hungry", {"restaurant", "fast food restaurant"}},
      {"where can I get coffee", {"cafe"}},
      {"I need a drink", {"bar", "pub"}},
      {"my car needs fuel", {"gas station"}},
      {"find me a place to park", {"parking lot"}},
      {"I need a place to sleep tonight", {"hotel"}},
      {"I want to borrow a book", {"library"}},
      {"I need to report a crime", {"police station"}},
      {"I have a toothache", {"dentist"}},
      {"I want to work out", {"gym"}},
      {"my dog is sick", {"veterinary clinic"}},
      {"I need to wash my clothes", {"laundromat"}},
      {"where can I exchange money", {"currency exchange", "bank"}},
      {"a quick burger", {"fast food restaurant"}},
      {"somewhere to eat", {"restaurant", "fast food restaurant"}},
      {"take me to the nearest gas station", {"gas station"}},
      {"I need to charge my electric car", {"charging station"}},
      {"I need a bathroom", {"public toilet"}},
      {"I feel sick", {"doctors office", "hospital", "pharmacy"}},
      {"I need to pick up my prescription", {"pharmacy"}},
      {"let's grab a beer", {"pub", "bar"}},
      {"I want to go swimming", {"swimming pool"}},
      {"take me to the park", {"park"}},
      {"I want to buy a book", {"bookstore"}},
      {"my car is dirty", {"car wash"}},
      {"I need to mail a letter", {"post office", "mailbox"}},
      {"I want to watch a movie", {"movie theater"}},
      {"I need groceries", {"supermarket"}},
      {"I need a haircut", {"hair salon"}},
      {"I want to buy flowers", {"florist"}},
      {"I was robbed", {"police station"}},
      {"I broke my arm", {"hospital"}},
      {"I want some ice cream", {"ice cream shop"}},
      {"where can I buy bread", {"bakery"}},
      {"take me to the train station", {"train station"}},
      {"I need to catch a bus", {"bus stop"}},
      {"I need a taxi", {"taxi stand"}},
      {"take me to a fountain", {"fountain"}},
      {"I'd like to see a statue", {"statue"}},
      {"where can I pray", {"place of worship"}},
      {"I want to see the view", {"viewpoint"}},
      {"my kids want to play", {"playground"}},
      {"my car broke down", {"auto repair shop"}},
      {"I need to throw away some trash", {"trash can"}},
      {"I need a hammer", {"hardware store"}},
      {"my cat needs food", {"pet store"}},
      {"take me to the museum", {"museum"}},
      {"I need to deposit a check", {"bank"}},
      {"I want a bottle of wine", {"liquor store"}},
      {"I'm thirsty", {"drinking fountain", "cafe"}},
      {"I need snacks", {"convenience store"}},
  };
  return table;
}

const std::vector<Request>& HeldOutTable() {
  static const std::vector<Request> table = {
      {"is there anywhere I can grab a bite", {"restaurant", "fast food restaurant"}},
      {"I'm dying for a cup of coffee", {"cafe"}},
      {"I'm out of cash", {"atm", "bank"}},
      {"where can I get a pizza", {"restaurant", "fast food restaurant"}},
      {"I need to fill up the car", {"gas station"}},
      {"the tank is almost empty", {"gas station"}},
      {"I need somewhere to leave the car for a few hours", {"parking lot"}},
      {"we need a hotel for tonight", {"hotel"}},
      {"I feel like I'm going to throw up", {"doctors office", "hospital", "pharmacy"}},
      {"someone broke into my car", {"police station"}},
      {"I chipped a tooth", {"dentist"}},
      {"I want to go for a swim", {"swimming pool"}},
      {"I want to hit the gym", {"gym"}},
      {"my puppy is limping", {"veterinary clinic"}},
      {"I have a pile of dirty laundry", {"laundromat"}},
      {"I need to change dollars into euros", {"currency exchange", "bank"}},
      {"can we stop for some fries", {"fast food restaurant"}},
      {"I have to go to the bathroom", {"public toilet"}},
      {"I need painkillers", {"pharmacy"}},
      {"where can I get a haircut around here", {"hair salon"}},
      {"I'd like to pick up a bouquet for my wife", {"florist"}},
      {"I need to post a parcel", {"post office"}},
      {"I'd love a pint", {"pub", "bar"}},
      {"my electric car is running low", {"charging station"}},
      {"I need a place to wait for the bus", {"bus stop"}},
      {"I want to see a film tonight", {"movie theater"}},
      {"I want to buy a new dress", {"clothing store"}},
      {"my wife is going into labor", {"hospital"}},
      {"where can I get a loaf of bread", {"bakery"}},
      {"let's get dessert", {"ice cream shop"}},
      {"somewhere the kids can run around", {"playground", "park"}},
      {"I need a bench to rest my legs", {"bench"}},
      {"I need to throw out this garbage", {"trash can"}},
      {"I want to buy a screwdriver", {"hardware store"}},
      {"find me a quiet spot to read", {"library"}},
      {"I'm feeling under the weather", {"doctors office", "pharmacy"}},
      {"I need a cab to the airport", {"taxi stand"}},
  };
  return table;
}

const std::vector<Request>& OtherWordsTable() {
  static const std::vector<Request> table = {
      {"take me to the coffee shop", {"cafe"}},
      {"the old stone fountain", {"fountain"}},
      {"drive me to the dog park", {"park"}},
      {"a big oak tree", {"tree"}},
      {"stop at the traffic light", {"traffic signals"}},
      {"the post box on the corner", {"mailbox"}},
      {"the lamp post", {"street lamp"}},
      {"the zebra crossing", {"crosswalk"}},
      {"the pedestrian crossing", {"crosswalk"}},
      {"a fire hydrant", {"fire hydrant"}},
      {"the bus station", {"bus stop"}},
      {"the nearest grocery store", {"supermarket", "convenience store"}},
      {"the police officer", {"police station"}},
      {"a stop sign", {"stop sign"}},
      {"the streetlight", {"street lamp"}},
  };
  return table;
}

const std::vector<std::string>& NothingRequests() {
  static const std::vector<std::string> requests = {
      "take me to the moon", "I want a unicorn", "asdfgh", "qwerty uiop",
      "the meaning of life", "I want to fly to Mars", "a purple elephant", "xyzzy",
  };
  return requests;
}

}  // namespace altpilot::goal_gateway::testing
