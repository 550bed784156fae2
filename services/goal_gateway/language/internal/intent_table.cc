#include "services/goal_gateway/language/internal/intent_table.h"

#include <algorithm>
#include <array>
#include <utility>

namespace altpilot::goal_gateway::internal {
namespace {

// Grouped by need. Descriptions are tag texts of services/map/internal/osm_tag_table.cc, so an
// intent finds its landmarks by the tag itself. Cue words are lemmas; inflections come from
// WordNet. A cue for a need names the need or what satisfies it, not a particular sentence.
constexpr IntentEntry kIntents[] = {
    // Money.
    {"cash", "atm", "cash~n | money | withdraw | withdrawal | atm | cash machine | cashpoint"},
    {"banking", "bank",
     "deposit | bank account | open + account | loan | mortgage | cash + check, cheque"},
    {"currency", "currency exchange",
     "exchange, change, convert + money, currency, cash, dollar, euro, yen | currency | "
     "exchange rate | foreign + money, cash"},

    // Food and drink.
    {"hunger", "restaurant",
     "hungry~a | hunger | starve | eat | food | meal | lunch~n | dinner | supper | brunch | dine | "
     "grab + bite | cuisine | steak | pasta | noodle | book:v + table | @dish#2"},
    {"fast_food", "fast food restaurant",
     "fast food | burger | hamburger | cheeseburger | fries | french fries | drive thru | "
     "drive through | hot dog | kebab | nugget | fried chicken | takeaway | take away | takeout"},
    {"coffee", "cafe",
     "coffee | espresso | cappuccino | latte | tea | caffeine | breakfast | @beverage#1"},
    {"bakery", "bakery",
     "bread | loaf | cake | pastry | croissant | bagel | donut | doughnut | muffin | "
     "@baked_goods#1"},
    {"dessert", "ice cream shop",
     "ice cream | gelato | sorbet | frozen yogurt | dessert~n | sundae | milkshake"},
    {"beer", "pub", "beer | pint | ale | lager"},
    {"drinks", "bar", "drink | cocktail | booze | whiskey | nightcap | happy hour | @alcohol#1"},
    {"liquor", "liquor store",
     "buy, purchase + alcohol, beer, wine, liquor, booze, @alcohol#1 | liquor | "
     "bottle + wine, beer, whiskey, vodka"},
    {"thirst", "drinking fountain",
     "thirsty~a | thirst | drink + water | drinking water | water fountain | "
     "fill, refill + water, bottle"},
    {"groceries", "supermarket",
     "grocery | groceries | milk | egg | vegetable | fruit | @produce#1 | "
     "buy, shop + food, meat | grocery shopping"},
    {"convenience", "convenience store",
     "snack~n | chips | candy | cigarette | soda | lottery ticket | corner shop | bodega | minimart"},

    // Health.
    {"medicine", "pharmacy",
     "medicine | medication | prescription | pharmacy | chemist | drugstore | pill | aspirin | "
     "painkiller | headache | bandage | band aid | @medicine#2 | @drug#1"},
    {"illness", "doctors office",
     "sick~a | ill | unwell | doctor~n | checkup | check up | fever | flu | cough | pain | ache | "
     "vaccine | vaccination | @symptom#1 | @disease#1 | @illness#1"},
    {"emergency", "hospital",
     "hospital | emergency | ambulance | hurt | injure | bleed | wound | accident | heart attack | "
     "broken, break + arm, leg, bone, wrist, ankle | pregnant | @injury#1"},
    {"teeth", "dentist", "toothache~n | tooth | dentist | cavity | dental"},
    {"pet_health", "veterinary clinic",
     "vet | veterinarian | "
     "pet, dog, cat, puppy, kitten, @domestic_animal#1 + sick~a, ill, hurt, injure, vomit, "
     "limp, @symptom#1, @disease#1, @injury#1"},
    {"pet_supplies", "pet store",
     "pet food | dog food | cat food | "
     "pet, dog, cat, puppy, kitten + food, toy, leash, supplies, litter, treat"},

    // The car.
    {"fuel", "gas station",
     "fuel | gas | gasoline | petrol~n | diesel | refuel | fill up | tank + empty, low, fill"},
    {"ev_charging", "charging station",
     "charge, recharge + car, vehicle, ev, tesla, electric | ev | charger | charging station | "
     "electric car | electric vehicle | battery + low, empty, dead, flat"},
    {"car_wash", "car wash", "wash, clean + car, vehicle, truck | car wash | dirty + car"},
    {"car_repair", "auto repair shop",
     "mechanic~n | repair, fix + car, vehicle, engine, brake | "
     "car, vehicle, engine + broken, break, noise, trouble, problem, smoke | break down | "
     "breakdown | flat tire | tire:n | oil change"},
    {"parking", "parking lot", "park:v | parking | parking lot | leave + car"},

    // A place to stay, to rest.
    {"lodging", "hotel",
     "sleep~v | stay | stay + night | overnight | spend + night | room | book:v + room | "
     "hotel | motel | hostel | lodging | accommodation | bed | check in | tired~a | crash:v + tonight, night"},
    {"rest", "bench", "sit~v | sit down | seat | rest | bench | take + seat | tired + leg, foot"},
    {"toilet", "public toilet",
     "toilet | bathroom | restroom | rest room | lavatory | loo | wc | pee | urinate | potty | "
     "washroom | men's room | ladies room"},

    // Safety.
    {"crime", "police station",
     "crime~n | rob | mugged | steal | police~n | cop | theft | thief | burglary | burglar | "
     "assault | harass | report + crime, theft | lost + wallet, passport, purse"},
    {"fire", "fire station", "fire:n | firefighter | fireman"},
    {"weather", "shelter", "rain~n | raining | pouring | downpour | storm | hail | shelter"},

    // Errands and shopping.
    {"laundry", "laundromat",
     "laundry | laundromat | wash, clean + clothes, laundry, shirt, sheet, @clothing#1 | "
     "dirty + clothes, laundry | washing machine"},
    {"clothes", "clothing store",
     "clothes | clothing | outfit | @clothing#1 | buy, shop + clothes, dress, shirt, jacket, jeans"},
    {"haircut", "hair salon", "haircut | hair | barber | hairdresser | shave"},
    {"flowers", "florist", "flower | bouquet | florist | @flower#1 | @flower#2"},
    {"borrow_books", "library",
     "borrow, rent, return, lend + book, novel, dvd | library | study | read"},
    {"buy_books", "bookstore", "buy, purchase, shop + book, novel, magazine, comic | bookstore"},
    {"mail", "post office",
     "mail | post, send, ship + letter, package, parcel, packet, postcard | stamp | parcel | package | "
     "letter"},
    {"trash", "trash can", "trash~n | garbage | rubbish | litter | throw away"},
    {"tools", "hardware store", "hardware | tool | hammer | screw | drill | paint"},

    // Going out, getting around.
    {"movies", "movie theater", "movie~n | film | cinema | watch + movie, film | showtime"},
    {"worship", "place of worship",
     "pray | worship | church | mosque | temple | synagogue | chapel"},
    {"culture", "museum", "museum | exhibit | exhibition | painting | art | dinosaur"},
    {"public_art", "artwork", "piece of art | work of art | artwork | public art | art + outdoor, street, public"},
    {"view", "viewpoint", "view | scenery | sunset | panorama | vista | lookout | overlook"},
    {"play", "playground",
     "playground | swing | play + kid, child, son, daughter | run around | burn off, let off + energy, steam"},
    {"outdoors", "park", "picnic | jog | stroll | fresh air | walk + dog"},
    {"exercise", "gym",
     "work out | exercise~n | workout | gym | fitness | lift + weight | weightlifting"},
    {"swim", "swimming pool", "swim | swimming | pool"},
    {"train", "train station", "train:n | railway | catch + train"},
    {"bus", "bus stop", "bus | catch + bus"},
    {"taxi", "taxi stand", "taxi | cab"},

    // Things on the road, by the names people give them.
    {"turning", "turning circle", "turnaround | turning circle | turning loop | cul de sac"},
    {"pedestrian_crossing", "crosswalk",
     "crosswalk | crossing:n | zebra crossing | pelican crossing | pedestrian + crossing, light, signal"},
    {"rail_crossing", "railroad crossing",
     "level crossing | railroad crossing | railway crossing | rail crossing | train crossing"},
    {"phone_booth", "phone booth", "phone box | telephone box | call box | payphone | pay phone | phone booth"},
};

constexpr FramingEntry kFraming[] = {
    {"take me to", true},       {"take us to", true},         {"drive me to", true},
    {"drive us to", true},      {"bring me to", true},        {"bring us to", true},
    {"get me to", true},        {"get us to", true},          {"go to", true},
    {"going to", true},         {"head to", true},            {"heading to", true},
    {"navigate to", true},      {"directions to", true},      {"route to", true},
    {"drop me at", true},       {"drop me off at", true},     {"stop at", true},
    {"stop by", true},          {"swing by", true},           {"take me", false},
    {"take us", false},         {"drive me", false},          {"bring me", false},
    {"find me", false},         {"show me", false},           {"get me", false},
    {"look for", false},        {"looking for", false},       {"search for", false},
    {"where is", false},        {"where are", false},         {"where can i", false},
    {"where can we", false},    {"is there", false},          {"are there", false},
    {"right now", false},       {"as soon as possible", false}, {"i would like", false},
    {"i'd like", false},        {"can you", false},           {"could you", false},
};

// Sorted, for binary search.
constexpr auto kExtraStopWords = std::to_array<std::string_view>({
    "able", "anyplace", "asap", "badly", "currently", "desperately", "direct", "drive", "driving",
    "feel", "feeling", "felt", "gonna", "gotta", "hello", "hey", "hi", "hope", "id", "im",
    "immediately", "ive", "kindly", "look", "love", "maybe", "navigate", "needed", "ok", "okay",
    "perhaps", "pls", "plz", "prefer", "really", "right", "search", "see", "someplace", "soon",
    "thank", "thanks", "today", "tonight", "try", "trying", "urgently", "visit", "wanted", "wish",
});
static_assert(std::is_sorted(kExtraStopWords.begin(), kExtraStopWords.end()));

constexpr std::string_view kLocatives[] = {
    "near", "next to", "close to", "beside", "behind", "opposite", "across from", "around",
};

constexpr std::string_view kPhraseEnds[] = {"in", "on", "at", "by", "along", "with", "for"};

// Intent name, then its stand-ins ('|'-separated tag texts).
constexpr std::pair<std::string_view, std::string_view> kStandIns[] = {
    {"cash", "bank"},
    {"currency", "bank"},
    {"hunger", "fast food restaurant|food court|cafe"},
    {"fast_food", "restaurant|food court"},
    {"beer", "bar|beer garden"},
    {"drinks", "pub|beer garden"},
    {"thirst", "water point|cafe"},
    {"groceries", "convenience store|greengrocer"},
    {"convenience", "supermarket"},
    {"medicine", "drugstore"},
    {"illness", "clinic|hospital|pharmacy"},
    {"emergency", "clinic"},
    {"lodging", "motel|hostel|guest house"},
    {"rest", "picnic table"},
    {"mail", "parcel locker"},
    {"exercise", "sports center"},
    {"bus", "bus station"},
    {"play", "park"},
    {"outdoors", "playground"},
    {"public_art", "statue|sculpture|mural|art installation|bust|mosaic|relief"},
};

}  // namespace

std::span<const IntentEntry> IntentTable() { return kIntents; }

std::vector<std::string_view> StandInKinds(std::string_view intent) {
  std::vector<std::string_view> out;
  for (const auto& [name, kinds] : kStandIns) {
    if (name != intent) continue;
    for (size_t start = 0; start <= kinds.size();) {
      const size_t bar = std::min(kinds.find('|', start), kinds.size());
      out.push_back(kinds.substr(start, bar - start));
      start = bar + 1;
    }
  }
  return out;
}

std::span<const FramingEntry> FramingTable() { return kFraming; }

bool IsExtraStopWord(std::string_view token) {
  return std::binary_search(kExtraStopWords.begin(), kExtraStopWords.end(), token);
}

std::span<const AbbreviationEntry> AbbreviationTable() {
  // Common British and American forms, spelled out as the kind of place they are (a bed and
  // breakfast is a guest house: spelled "bed and breakfast" it read as a need for breakfast, and
  // "emergency room" as a room); a written form is a run of letters, digits, "&" and "."
  // between spaces or punctuation, trailing dots dropped ("P.O." is "P.O").
  static constexpr AbbreviationEntry kAbbreviations[] = {
      {"b&b", false, "guest house"},       {"bnb", false, "guest house"},
      {"a&e", false, "hospital"},          {"ER", true, "hospital"},
      {"WC", true, "toilet"},              {"GP", true, "doctor"},
      {"P.O", true, "post office"},        {"EV", true, "electric car"},
      {"bbq", false, "barbecue"},          {"uni", false, "university"},
  };
  return kAbbreviations;
}

std::span<const std::string_view> LocativePhrases() { return kLocatives; }

bool IsPhraseEnd(std::string_view token) {
  return std::find(std::begin(kPhraseEnds), std::end(kPhraseEnds), token) != std::end(kPhraseEnds);
}

}  // namespace altpilot::goal_gateway::internal
