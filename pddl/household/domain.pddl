; DaTAPlan household: one joint domain for the robot and the human.
;
; Every action is parameterised by the acting actor (?a - actor).  Where only one actor can do an
; action, a static capability predicate says so (can-slice, can-iron, can-peel, can-light: the human
; only; can-auto-vacuum: the robot only).  Census: 19 types (18 + object), 104 predicates, 50 action
; schemas; counted per actor as the paper counts (one action per actor that can do it) that is 95
; actions: 45 both actors (90), 4 human-only, 1 robot-only (empty-out, added in issue 18, is not one of
; the paper's: without it a glass filled once could never take another drink).  Costs are
; durations in tenths of a second, given per actor by static functions that the problem writer fills
; in from the household geometry and cost factors; the planner minimises their sum.
; "No collaboration" is this same domain with a single actor object.
;
; Sharing work (issue 10): hands, carried containers and the wash cycle, in plain STRIPS (no
; conditional effects, no forall: the project grounds the domain itself and writes SAS for Fast Downward).
; - Hands are a count per actor: exactly one (hands-free ?a ?n) holds, over the count objects h0 h1 h2
;   (no hand objects: two symmetric hands would multiply the search space).  The static (grip ?i ?n ?m)
;   says "holding item ?i turns ?n free hands into ?m": (grip i h2 h1) and (grip i h1 h0) for a
;   one-handed item, only (grip i h2 h0) for a two-handed one (props heavy or large in the household
;   file: the tray, the laundry basket, the vacuum cleaner, the extinguisher; the pot is a one-handled
;   saucepan).  Every action that takes an item into the
;   hands (pick, take-out, unload-washer) moves the count from ?n to ?m; every action that lets one go
;   (place, put-in, throw-away, arrange-flowers, load-washer) moves it back.  An action that needs a free
;   hand without taking one (take-out-trash, auto-vacuum) binds (hands-free ?a ?n) with the static
;   (some ?n) (n >= 1).  So an actor carries two small things, or one big thing, and the count is one
;   multi-valued variable per actor (the translator proves the group).
; - Containers are items: an item (in ?i ?c) has no (on ...) fact, so it travels with ?c when ?c is
;   picked up (a plate on the tray, the egg on the plate: nesting is allowed by the static fits).  The
;   carriers are the tray (plates, bowls, glasses, mugs and food; two-handed), the basket (food, fruit,
;   vegetables, drinks; one-handed), the laundry basket (clothes; two-handed) and the pot.
; - The wash cycle: clothes go into the washer one by one (load-washer, which deletes (cycle-done ?p)),
;   one run-washer washes the whole load ((cycle-done ?p)), and a cheap per-item unload-washer takes an
;   item out clean and wet.  Clothes reach the washer only through load-washer (the washer accepts
;   nothing for place), so (cycle-done ?p) at unload time means the cycle ran after this item was
;   loaded: loading a new item invalidates a finished cycle.
(define (domain dataplan-household)
  (:requirements :strips :typing :negative-preconditions :equality :action-costs)

  (:types
    actor room place item count - object
    appliance - place
    container food fruit vegetable drink clothes electronics medicine tool decoration stationery plant - item)

  (:predicates
    ; --- where things are (fluents)
    (at ?a - actor ?p - place)
    (on ?i - item ?p - place)
    (in ?i - item ?c - container)
    (holding ?a - actor ?i - item)
    (hands-free ?a - actor ?n - count)
    ; --- places and appliances (fluents)
    (opened ?p - place)
    (accessible ?p - place)
    (switched-on ?p - place)
    (cycle-done ?p - place)
    (on-fire ?p - place)
    (extinguished ?p - place)
    (curtains-open ?p - place)
    (bin-full ?p - place)
    (trash-out ?p - place)
    ; --- food and drink (fluents)
    (filled ?c - container)
    (boiled ?i - item)
    (fried ?i - item)
    (toasted ?i - item)
    (baked ?i - item)
    (sliced ?i - item)
    (rinsed ?i - item)
    (unpeeled ?i - item)
    (peeled ?i - item)
    (drained ?i - item)
    (heated ?i - item)
    (wrapped ?i - item)
    (hot-water ?c - container)
    (poured ?i - item ?c - container)
    (empty ?c - container)
    (disposed ?i - item)
    (sorted ?m - medicine ?c - container)
    ; --- dishes, clothes, devices, decorations, rooms (fluents)
    (dirty ?i - item)
    (clean ?i - item)
    (wet ?i - clothes)
    (dry ?i - clothes)
    (ironed ?i - clothes)
    (folded ?i - clothes)
    (charged ?i - electronics)
    (plugged ?i - item)
    (dusted ?i - item)
    (lit ?i - item)
    (damp ?t - tool)
    (vacuumed ?r - room)
    (mopped ?r - room)
    (swept ?r - room)
    (wiped ?r - room)
    (aired ?r - room)
    ; --- statics: the house
    (place-in ?p - place ?r - room)
    (can-place ?i - item ?p - place)
    (fits ?i - item ?c - container)
    (openable ?p - place)
    (stove ?p - appliance)
    (oven ?p - appliance)
    (toaster ?p - appliance)
    (coffee-machine ?p - appliance)
    (microwave ?p - appliance)
    (washer ?p - appliance)
    (sink ?p - place)
    (drying-rack ?p - place)
    (ironing-board ?p - place)
    (folding-surface ?p - place)
    (charger ?p - place)
    (dustbin ?p - place)
    (worksurface ?p - place)
    (socket ?p - place)
    (window ?p - place)
    ; --- statics: hands
    (grip ?i - item ?n ?m - count)
    (some ?n - count)
    ; --- statics: objects
    (pickable ?i - item)
    (boilable ?i - item)
    (fryable ?i - item)
    (toastable ?i - item)
    (bakeable ?i - item)
    (sliceable ?i - item)
    (peelable ?i - item)
    (rinsable ?i - item)
    (leftover ?i - item)
    (pourable ?i - item)
    (brewable ?i - item)
    (steepable ?i - item)
    (candle ?i - decoration)
    (pot ?c - container)
    (pan ?c - container)
    (tray ?c - container)
    (kettle ?c - container)
    (fillable ?c - container)
    (microwave-safe ?c - container)
    (drinkware ?c - container)
    (tableware ?c - container)
    (pill-box ?c - container)
    (vase ?c - container)
    (vacuum-cleaner ?t - tool)
    (mop-tool ?t - tool)
    (broom ?t - tool)
    (cloth ?t - tool)
    (duster ?t - tool)
    (extinguisher ?t - tool)
    (lighter ?t - tool)
    (cling-film ?t - tool)
    ; --- statics: capabilities
    (can-slice ?a - actor)
    (can-iron ?a - actor)
    (can-peel ?a - actor)
    (can-light ?a - actor)
    (can-auto-vacuum ?a - actor))

  (:functions
    (total-cost) - number
    (travel-time ?a - actor ?from ?to - place) - number
    (open-time ?a - actor ?p - place) - number
    (close-time ?a - actor ?p - place) - number
    (open-curtains-time ?a - actor ?p - place) - number
    (switch-on-time ?a - actor ?p - appliance) - number
    (switch-off-time ?a - actor ?p - appliance) - number
    (pick-time ?a - actor ?i - item) - number
    (place-time ?a - actor ?i - item) - number
    (put-in-time ?a - actor ?i - item) - number
    (take-out-time ?a - actor ?i - item) - number
    (fill-time ?a - actor ?c - container) - number
    (boil-time ?a - actor ?i - item) - number
    (drain-time ?a - actor ?i - item) - number
    (fry-time ?a - actor ?i - item) - number
    (bake-time ?a - actor ?i - item) - number
    (toast-time ?a - actor ?i - item) - number
    (heat-time ?a - actor ?i - item) - number
    (brew-time ?a - actor ?i - item) - number
    (boil-water-time ?a - actor ?c - container) - number
    (make-tea-time ?a - actor ?i - item) - number
    (rinse-time ?a - actor ?i - item) - number
    (peel-time ?a - actor ?i - item) - number
    (slice-time ?a - actor ?i - item) - number
    (pour-time ?a - actor ?i - item) - number
    (empty-out-time ?a - actor ?c - container) - number
    (wrap-time ?a - actor ?i - item) - number
    (sort-pills-time ?a - actor ?m - medicine) - number
    (throw-away-time ?a - actor ?i - item) - number
    (scrape-time ?a - actor ?i - item) - number
    (take-out-trash-time ?a - actor ?p - place) - number
    (wash-dish-time ?a - actor ?c - container) - number
    (load-washer-time ?a - actor ?i - clothes) - number
    (run-washer-time ?a - actor ?p - appliance) - number
    (unload-washer-time ?a - actor ?i - clothes) - number
    (hang-dry-time ?a - actor ?i - clothes) - number
    (iron-time ?a - actor ?i - clothes) - number
    (fold-time ?a - actor ?i - clothes) - number
    (charge-time ?a - actor ?i - electronics) - number
    (unplug-time ?a - actor ?i - electronics) - number
    (dust-time ?a - actor ?i - electronics) - number
    (arrange-flowers-time ?a - actor ?i - plant) - number
    (light-candles-time ?a - actor ?i - decoration) - number
    (vacuum-time ?a - actor ?r - room) - number
    (auto-vacuum-time ?a - actor ?r - room) - number
    (mop-time ?a - actor ?r - room) - number
    (sweep-time ?a - actor ?r - room) - number
    (moisten-time ?a - actor ?t - tool) - number
    (wipe-time ?a - actor ?r - room) - number
    (air-time ?a - actor ?r - room) - number
    (extinguish-time ?a - actor ?p - place) - number)

  ; ------------------------------------------------------------------ moving
  (:action move
    :parameters (?a - actor ?from ?to - place)
    :precondition (and (at ?a ?from) (not (= ?from ?to)))
    :effect (and (not (at ?a ?from)) (at ?a ?to)
                 (increase (total-cost) (travel-time ?a ?from ?to))))

  ; ------------------------------------------------------------------ doors, windows and switches
  ; An appliance is switched off before its door is opened (the microwave, the oven).
  (:action open
    :parameters (?a - actor ?p - place)
    :precondition (and (at ?a ?p) (openable ?p) (not (opened ?p)) (not (switched-on ?p)))
    :effect (and (opened ?p) (accessible ?p)
                 (increase (total-cost) (open-time ?a ?p))))

  (:action close
    :parameters (?a - actor ?p - place)
    :precondition (and (at ?a ?p) (openable ?p) (opened ?p))
    :effect (and (not (opened ?p)) (not (accessible ?p))
                 (increase (total-cost) (close-time ?a ?p))))

  ; Curtains hang in front of every window: open them for daylight (and before airing the room).
  (:action open-curtains
    :parameters (?a - actor ?p - place)
    :precondition (and (at ?a ?p) (window ?p) (not (curtains-open ?p)))
    :effect (and (curtains-open ?p)
                 (increase (total-cost) (open-curtains-time ?a ?p))))

  (:action switch-on
    :parameters (?a - actor ?p - appliance)
    :precondition (and (at ?a ?p) (not (switched-on ?p)))
    :effect (and (switched-on ?p)
                 (increase (total-cost) (switch-on-time ?a ?p))))

  (:action switch-off
    :parameters (?a - actor ?p - appliance)
    :precondition (and (at ?a ?p) (switched-on ?p))
    :effect (and (not (switched-on ?p))
                 (increase (total-cost) (switch-off-time ?a ?p))))

  ; ------------------------------------------------------------------ fetching and placing
  ; A device on charge is tethered to its charger: unplug it before picking it up.  Lit candles stay put.
  ; ?n free hands before, ?m after: (grip ?i ?n ?m) (a two-handed item needs both).
  (:action pick
    :parameters (?a - actor ?i - item ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (on ?i ?p) (hands-free ?a ?n) (grip ?i ?n ?m) (accessible ?p) (pickable ?i)
                       (can-place ?i ?p) (not (plugged ?i)) (not (lit ?i)))
    :effect (and (not (on ?i ?p)) (not (hands-free ?a ?n)) (hands-free ?a ?m) (holding ?a ?i)
                 (increase (total-cost) (pick-time ?a ?i))))

  (:action place
    :parameters (?a - actor ?i - item ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (holding ?a ?i) (hands-free ?a ?m) (grip ?i ?n ?m) (accessible ?p)
                       (can-place ?i ?p))
    :effect (and (on ?i ?p) (not (hands-free ?a ?m)) (hands-free ?a ?n) (not (holding ?a ?i))
                 (increase (total-cost) (place-time ?a ?i))))

  (:action put-in
    :parameters (?a - actor ?i - item ?c - container ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (holding ?a ?i) (hands-free ?a ?m) (grip ?i ?n ?m) (on ?c ?p) (accessible ?p)
                       (fits ?i ?c) (can-place ?c ?p) (can-place ?i ?p) (not (dirty ?c)))
    :effect (and (in ?i ?c) (not (hands-free ?a ?m)) (hands-free ?a ?n) (not (holding ?a ?i))
                 (increase (total-cost) (put-in-time ?a ?i))))

  (:action take-out
    :parameters (?a - actor ?i - item ?c - container ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (in ?i ?c) (on ?c ?p) (hands-free ?a ?n) (grip ?i ?n ?m) (accessible ?p)
                       (fits ?i ?c) (can-place ?c ?p) (can-place ?i ?p))
    :effect (and (not (in ?i ?c)) (not (hands-free ?a ?n)) (hands-free ?a ?m) (holding ?a ?i)
                 (increase (total-cost) (take-out-time ?a ?i))))

  ; ------------------------------------------------------------------ cooking
  ; Pots, kettles and vases are filled with water at the sink.
  (:action fill
    :parameters (?a - actor ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (fillable ?c) (not (filled ?c)) (not (dirty ?c)))
    :effect (and (filled ?c)
                 (increase (total-cost) (fill-time ?a ?c))))

  ; Potatoes are cooked peeled: boiling and frying wait until an unpeeled item is peeled.
  (:action boil
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (stove ?p) (switched-on ?p) (on ?c ?p) (pot ?c) (filled ?c) (in ?i ?c)
                       (boilable ?i) (fits ?i ?c) (not (unpeeled ?i)))
    :effect (and (boiled ?i)
                 (increase (total-cost) (boil-time ?a ?i))))

  ; Pour the cooking water off at the sink (pasta, potatoes); the pot is then empty of water.
  (:action drain
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (pot ?c) (filled ?c) (in ?i ?c) (boiled ?i)
                       (boilable ?i) (fits ?i ?c))
    :effect (and (drained ?i) (not (filled ?c))
                 (increase (total-cost) (drain-time ?a ?i))))

  (:action fry
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (stove ?p) (switched-on ?p) (on ?c ?p) (pan ?c) (in ?i ?c)
                       (fryable ?i) (fits ?i ?c) (not (unpeeled ?i)))
    :effect (and (fried ?i)
                 (increase (total-cost) (fry-time ?a ?i))))

  (:action bake
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (oven ?p) (switched-on ?p) (on ?c ?p) (tray ?c) (in ?i ?c)
                       (bakeable ?i) (fits ?i ?c))
    :effect (and (baked ?i)
                 (increase (total-cost) (bake-time ?a ?i))))

  (:action toast
    :parameters (?a - actor ?i - item ?p - appliance)
    :precondition (and (at ?a ?p) (toaster ?p) (switched-on ?p) (on ?i ?p) (toastable ?i))
    :effect (and (toasted ?i)
                 (increase (total-cost) (toast-time ?a ?i))))

  ; Reheat food in a microwave-safe dish; the microwave runs with its door closed.
  (:action heat
    :parameters (?a - actor ?i - food ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (microwave ?p) (switched-on ?p) (not (opened ?p)) (on ?c ?p)
                       (microwave-safe ?c) (in ?i ?c) (fits ?i ?c))
    :effect (and (heated ?i)
                 (increase (total-cost) (heat-time ?a ?i))))

  (:action brew
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (coffee-machine ?p) (switched-on ?p) (on ?i ?p) (brewable ?i) (on ?c ?p)
                       (drinkware ?c) (empty ?c) (not (dirty ?c)))
    :effect (and (poured ?i ?c) (not (empty ?c))
                 (increase (total-cost) (brew-time ?a ?i))))

  ; The kettle boils its water where it can be plugged in (the kitchen counter's socket).
  (:action boil-water
    :parameters (?a - actor ?c - container ?p - place)
    :precondition (and (at ?a ?p) (socket ?p) (on ?c ?p) (kettle ?c) (filled ?c) (can-place ?c ?p))
    :effect (and (hot-water ?c)
                 (increase (total-cost) (boil-water-time ?a ?c))))

  ; Pour hot water from the kettle in hand onto a tea bag in a cup.
  (:action make-tea
    :parameters (?a - actor ?i - drink ?c - container ?k - container ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?k) (kettle ?k) (hot-water ?k) (steepable ?i) (in ?i ?c)
                       (on ?c ?p) (drinkware ?c) (empty ?c) (not (dirty ?c)) (can-place ?c ?p) (accessible ?p))
    :effect (and (poured ?i ?c) (not (empty ?c))
                 (increase (total-cost) (make-tea-time ?a ?i))))

  (:action rinse
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?i) (rinsable ?i))
    :effect (and (rinsed ?i)
                 (increase (total-cost) (rinse-time ?a ?i))))

  (:action peel
    :parameters (?a - actor ?i - vegetable ?p - place)
    :precondition (and (at ?a ?p) (worksurface ?p) (on ?i ?p) (peelable ?i) (unpeeled ?i) (can-peel ?a))
    :effect (and (not (unpeeled ?i)) (peeled ?i)
                 (increase (total-cost) (peel-time ?a ?i))))

  (:action slice
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (worksurface ?p) (on ?i ?p) (sliceable ?i) (rinsed ?i) (can-slice ?a))
    :effect (and (sliced ?i)
                 (increase (total-cost) (slice-time ?a ?i))))

  (:action pour
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?i) (pourable ?i) (on ?c ?p) (fits ?i ?c) (empty ?c)
                       (can-place ?c ?p) (can-place ?i ?p) (not (dirty ?c)) (accessible ?p))
    :effect (and (poured ?i ?c) (not (empty ?c))
                 (increase (total-cost) (pour-time ?a ?i))))

  ; Tip a drink out at the sink: the glass or mug is empty again, and dirty (wash it before pouring again),
  ; so a drinkware item filled once can be reused for another drink.
  (:action empty-out
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (drinkware ?c) (pourable ?i) (fits ?i ?c) (poured ?i ?c))
    :effect (and (not (poured ?i ?c)) (empty ?c) (dirty ?c) (not (clean ?c))
                 (increase (total-cost) (empty-out-time ?a ?c))))

  ; Sort the day's doses from the medicine pack into the pill box.
  (:action sort-pills
    :parameters (?a - actor ?m - medicine ?c - container ?p - place)
    :precondition (and (at ?a ?p) (worksurface ?p) (on ?m ?p) (can-place ?m ?p) (on ?c ?p) (pill-box ?c)
                       (can-place ?c ?p))
    :effect (and (sorted ?m ?c)
                 (increase (total-cost) (sort-pills-time ?a ?m))))

  ; ------------------------------------------------------------------ leftovers, remaining food, trash
  ; Cover food with cling film before it goes into the fridge.
  (:action wrap
    :parameters (?a - actor ?i - food ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (worksurface ?p) (on ?i ?p) (holding ?a ?t) (cling-film ?t) (can-place ?i ?p))
    :effect (and (wrapped ?i)
                 (increase (total-cost) (wrap-time ?a ?i))))

  (:action throw-away
    :parameters (?a - actor ?i - item ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (dustbin ?p) (holding ?a ?i) (hands-free ?a ?m) (grip ?i ?n ?m) (leftover ?i))
    :effect (and (disposed ?i) (not (hands-free ?a ?m)) (hands-free ?a ?n) (not (holding ?a ?i)) (bin-full ?p) (not (trash-out ?p))
                 (increase (total-cost) (throw-away-time ?a ?i))))

  (:action scrape
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (dustbin ?p) (holding ?a ?c) (in ?i ?c) (leftover ?i))
    :effect (and (disposed ?i) (not (in ?i ?c)) (dirty ?c) (not (clean ?c)) (bin-full ?p) (not (trash-out ?p))
                 (increase (total-cost) (scrape-time ?a ?i))))

  ; Tie up the full bin bag and take it out to the bins outside.
  (:action take-out-trash
    :parameters (?a - actor ?p - place ?n - count)
    :precondition (and (at ?a ?p) (dustbin ?p) (bin-full ?p) (hands-free ?a ?n) (some ?n))
    :effect (and (not (bin-full ?p)) (trash-out ?p)
                 (increase (total-cost) (take-out-trash-time ?a ?p))))

  ; ------------------------------------------------------------------ dishes and laundry
  (:action wash-dish
    :parameters (?a - actor ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (tableware ?c) (dirty ?c))
    :effect (and (not (dirty ?c)) (clean ?c)
                 (increase (total-cost) (wash-dish-time ?a ?c))))

  ; The wash cycle: load the clothes one by one, run one cycle, unload each clean and wet.  Loading
  ; cancels a finished cycle, so (cycle-done ?p) at unload means this item went through the cycle.
  (:action load-washer
    :parameters (?a - actor ?i - clothes ?p - appliance ?n ?m - count)
    :precondition (and (at ?a ?p) (washer ?p) (holding ?a ?i) (hands-free ?a ?m) (grip ?i ?n ?m))
    :effect (and (on ?i ?p) (not (holding ?a ?i)) (not (hands-free ?a ?m)) (hands-free ?a ?n) (not (cycle-done ?p))
                 (increase (total-cost) (load-washer-time ?a ?i))))

  (:action run-washer
    :parameters (?a - actor ?p - appliance)
    :precondition (and (at ?a ?p) (washer ?p) (not (cycle-done ?p)))
    :effect (and (cycle-done ?p)
                 (increase (total-cost) (run-washer-time ?a ?p))))

  (:action unload-washer
    :parameters (?a - actor ?i - clothes ?p - appliance ?n ?m - count)
    :precondition (and (at ?a ?p) (washer ?p) (on ?i ?p) (cycle-done ?p) (hands-free ?a ?n) (grip ?i ?n ?m))
    :effect (and (not (on ?i ?p)) (holding ?a ?i) (not (hands-free ?a ?n)) (hands-free ?a ?m)
                 (not (dirty ?i)) (clean ?i) (wet ?i) (not (dry ?i)) (not (folded ?i))
                 (increase (total-cost) (unload-washer-time ?a ?i))))

  (:action hang-dry
    :parameters (?a - actor ?i - clothes ?p - place)
    :precondition (and (at ?a ?p) (drying-rack ?p) (on ?i ?p) (wet ?i))
    :effect (and (not (wet ?i)) (dry ?i)
                 (increase (total-cost) (hang-dry-time ?a ?i))))

  (:action iron
    :parameters (?a - actor ?i - clothes ?p - place)
    :precondition (and (at ?a ?p) (ironing-board ?p) (on ?i ?p) (clean ?i) (dry ?i) (can-iron ?a))
    :effect (and (ironed ?i)
                 (increase (total-cost) (iron-time ?a ?i))))

  (:action fold
    :parameters (?a - actor ?i - clothes ?p - place)
    :precondition (and (at ?a ?p) (folding-surface ?p) (on ?i ?p) (clean ?i) (dry ?i))
    :effect (and (folded ?i)
                 (increase (total-cost) (fold-time ?a ?i))))

  ; ------------------------------------------------------------------ devices
  (:action charge
    :parameters (?a - actor ?i - electronics ?p - place)
    :precondition (and (at ?a ?p) (charger ?p) (on ?i ?p) (not (charged ?i)))
    :effect (and (charged ?i) (plugged ?i)
                 (increase (total-cost) (charge-time ?a ?i))))

  (:action unplug
    :parameters (?a - actor ?i - electronics ?p - place)
    :precondition (and (at ?a ?p) (charger ?p) (on ?i ?p) (plugged ?i))
    :effect (and (not (plugged ?i))
                 (increase (total-cost) (unplug-time ?a ?i))))

  (:action dust
    :parameters (?a - actor ?i - electronics ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?t) (duster ?t) (on ?i ?p) (can-place ?i ?p))
    :effect (and (dusted ?i)
                 (increase (total-cost) (dust-time ?a ?i))))

  ; ------------------------------------------------------------------ decorating
  (:action arrange-flowers
    :parameters (?a - actor ?i - plant ?c - container ?p - place ?n ?m - count)
    :precondition (and (at ?a ?p) (holding ?a ?i) (hands-free ?a ?m) (grip ?i ?n ?m) (on ?c ?p) (vase ?c) (filled ?c)
                       (accessible ?p) (can-place ?c ?p))
    :effect (and (in ?i ?c) (not (hands-free ?a ?m)) (hands-free ?a ?n) (not (holding ?a ?i))
                 (increase (total-cost) (arrange-flowers-time ?a ?i))))

  ; An open flame: the human's job.
  (:action light-candles
    :parameters (?a - actor ?i - decoration ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (on ?i ?p) (candle ?i) (can-place ?i ?p) (holding ?a ?t) (lighter ?t)
                       (can-light ?a))
    :effect (and (lit ?i)
                 (increase (total-cost) (light-candles-time ?a ?i))))

  ; ------------------------------------------------------------------ rooms
  (:action vacuum
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (vacuum-cleaner ?t))
    :effect (and (vacuumed ?r)
                 (increase (total-cost) (vacuum-time ?a ?r))))

  ; The robot's own suction unit: no vacuum cleaner to fetch, but slower than one.
  (:action auto-vacuum
    :parameters (?a - actor ?r - room ?p - place ?n - count)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (hands-free ?a ?n) (some ?n) (can-auto-vacuum ?a))
    :effect (and (vacuumed ?r)
                 (increase (total-cost) (auto-vacuum-time ?a ?r))))

  (:action mop
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (mop-tool ?t))
    :effect (and (mopped ?r)
                 (increase (total-cost) (mop-time ?a ?r))))

  (:action sweep
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (broom ?t))
    :effect (and (swept ?r)
                 (increase (total-cost) (sweep-time ?a ?r))))

  ; Wet the cloth at the sink, then wipe the room's surfaces with it.
  (:action moisten
    :parameters (?a - actor ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?t) (cloth ?t))
    :effect (and (damp ?t)
                 (increase (total-cost) (moisten-time ?a ?t))))

  (:action wipe
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (cloth ?t) (damp ?t))
    :effect (and (wiped ?r)
                 (increase (total-cost) (wipe-time ?a ?r))))

  ; Air a room: curtains and window open.
  (:action air
    :parameters (?a - actor ?r - room ?p - place)
    :precondition (and (at ?a ?p) (window ?p) (place-in ?p ?r) (opened ?p) (curtains-open ?p))
    :effect (and (aired ?r)
                 (increase (total-cost) (air-time ?a ?r))))

  (:action extinguish
    :parameters (?a - actor ?p - place ?t - tool)
    :precondition (and (at ?a ?p) (on-fire ?p) (holding ?a ?t) (extinguisher ?t))
    :effect (and (not (on-fire ?p)) (extinguished ?p)
                 (increase (total-cost) (extinguish-time ?a ?p)))))
