; DaTAPlan household: one joint domain for the robot and the human.
;
; Every action is parameterised by the acting actor (?a - actor).  Where only one actor can do an
; action, a static capability predicate says so (can-slice, can-iron: the human only).  Costs are
; durations in tenths of a second, given per actor by static functions that the problem writer fills
; in from the household geometry and cost factors; the planner minimises their sum.
; "No collaboration" is this same domain with a single actor object.
(define (domain dataplan-household)
  (:requirements :strips :typing :negative-preconditions :equality :action-costs)

  (:types
    actor room place item - object
    appliance - place
    container food fruit vegetable drink clothes electronics medicine tool decoration stationery - item)

  (:predicates
    ; --- where things are (fluents)
    (at ?a - actor ?p - place)
    (on ?i - item ?p - place)
    (in ?i - item ?c - container)
    (holding ?a - actor ?i - item)
    (hand-free ?a - actor)
    ; --- places and appliances (fluents)
    (opened ?p - place)
    (accessible ?p - place)
    (switched-on ?p - appliance)
    (on-fire ?p - place)
    (extinguished ?p - place)
    ; --- food and drink (fluents)
    (filled ?c - container)
    (boiled ?i - item)
    (fried ?i - item)
    (toasted ?i - item)
    (baked ?i - item)
    (sliced ?i - item)
    (rinsed ?i - item)
    (poured ?i - item ?c - container)
    (empty ?c - container)
    (disposed ?i - item)
    ; --- dishes, clothes, devices, rooms (fluents)
    (dirty ?i - item)
    (clean ?i - item)
    (wet ?i - clothes)
    (dry ?i - clothes)
    (ironed ?i - clothes)
    (charged ?i - electronics)
    (dusted ?i - item)
    (vacuumed ?r - room)
    (mopped ?r - room)
    ; --- statics: the house
    (place-in ?p - place ?r - room)
    (can-place ?i - item ?p - place)
    (fits ?i - item ?c - container)
    (openable ?p - place)
    (stove ?p - appliance)
    (oven ?p - appliance)
    (toaster ?p - appliance)
    (coffee-machine ?p - appliance)
    (washer ?p - appliance)
    (sink ?p - place)
    (drying-rack ?p - place)
    (ironing-board ?p - place)
    (charger ?p - place)
    (dustbin ?p - place)
    (worksurface ?p - place)
    ; --- statics: objects
    (pickable ?i - item)
    (boilable ?i - item)
    (fryable ?i - item)
    (toastable ?i - item)
    (bakeable ?i - item)
    (sliceable ?i - item)
    (rinsable ?i - item)
    (leftover ?i - item)
    (pourable ?i - item)
    (brewable ?i - item)
    (pot ?c - container)
    (pan ?c - container)
    (tray ?c - container)
    (drinkware ?c - container)
    (tableware ?c - container)
    (vacuum-cleaner ?t - tool)
    (mop-tool ?t - tool)
    (duster ?t - tool)
    (extinguisher ?t - tool)
    ; --- statics: capabilities
    (can-slice ?a - actor)
    (can-iron ?a - actor))

  (:functions
    (total-cost) - number
    (travel-time ?a - actor ?from ?to - place) - number
    (open-time ?a - actor ?p - place) - number
    (close-time ?a - actor ?p - place) - number
    (switch-on-time ?a - actor ?p - appliance) - number
    (switch-off-time ?a - actor ?p - appliance) - number
    (pick-time ?a - actor ?i - item) - number
    (place-time ?a - actor ?i - item) - number
    (put-in-time ?a - actor ?i - item) - number
    (take-out-time ?a - actor ?i - item) - number
    (fill-time ?a - actor ?c - container) - number
    (boil-time ?a - actor ?i - item) - number
    (fry-time ?a - actor ?i - item) - number
    (bake-time ?a - actor ?i - item) - number
    (toast-time ?a - actor ?i - item) - number
    (brew-time ?a - actor ?i - item) - number
    (rinse-time ?a - actor ?i - item) - number
    (slice-time ?a - actor ?i - item) - number
    (pour-time ?a - actor ?i - item) - number
    (throw-away-time ?a - actor ?i - item) - number
    (scrape-time ?a - actor ?i - item) - number
    (wash-dish-time ?a - actor ?c - container) - number
    (wash-clothes-time ?a - actor ?i - clothes) - number
    (hang-dry-time ?a - actor ?i - clothes) - number
    (iron-time ?a - actor ?i - clothes) - number
    (charge-time ?a - actor ?i - electronics) - number
    (dust-time ?a - actor ?i - electronics) - number
    (vacuum-time ?a - actor ?r - room) - number
    (mop-time ?a - actor ?r - room) - number
    (extinguish-time ?a - actor ?p - place) - number)

  ; ------------------------------------------------------------------ moving
  (:action move
    :parameters (?a - actor ?from ?to - place)
    :precondition (and (at ?a ?from) (not (= ?from ?to)))
    :effect (and (not (at ?a ?from)) (at ?a ?to)
                 (increase (total-cost) (travel-time ?a ?from ?to))))

  ; ------------------------------------------------------------------ doors and switches
  (:action open
    :parameters (?a - actor ?p - place)
    :precondition (and (at ?a ?p) (openable ?p) (not (opened ?p)))
    :effect (and (opened ?p) (accessible ?p)
                 (increase (total-cost) (open-time ?a ?p))))

  (:action close
    :parameters (?a - actor ?p - place)
    :precondition (and (at ?a ?p) (openable ?p) (opened ?p))
    :effect (and (not (opened ?p)) (not (accessible ?p))
                 (increase (total-cost) (close-time ?a ?p))))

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
  (:action pick
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (on ?i ?p) (hand-free ?a) (accessible ?p) (pickable ?i) (can-place ?i ?p))
    :effect (and (not (on ?i ?p)) (not (hand-free ?a)) (holding ?a ?i)
                 (increase (total-cost) (pick-time ?a ?i))))

  (:action place
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?i) (accessible ?p) (can-place ?i ?p))
    :effect (and (on ?i ?p) (hand-free ?a) (not (holding ?a ?i))
                 (increase (total-cost) (place-time ?a ?i))))

  (:action put-in
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?i) (on ?c ?p) (accessible ?p) (fits ?i ?c) (can-place ?c ?p)
                       (can-place ?i ?p) (not (dirty ?c)))
    :effect (and (in ?i ?c) (hand-free ?a) (not (holding ?a ?i))
                 (increase (total-cost) (put-in-time ?a ?i))))

  (:action take-out
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (in ?i ?c) (on ?c ?p) (hand-free ?a) (accessible ?p) (fits ?i ?c)
                       (can-place ?c ?p) (can-place ?i ?p))
    :effect (and (not (in ?i ?c)) (not (hand-free ?a)) (holding ?a ?i)
                 (increase (total-cost) (take-out-time ?a ?i))))

  ; ------------------------------------------------------------------ cooking
  (:action fill
    :parameters (?a - actor ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (pot ?c) (not (filled ?c)) (not (dirty ?c)))
    :effect (and (filled ?c)
                 (increase (total-cost) (fill-time ?a ?c))))

  (:action boil
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (stove ?p) (switched-on ?p) (on ?c ?p) (pot ?c) (filled ?c) (in ?i ?c)
                       (boilable ?i) (fits ?i ?c))
    :effect (and (boiled ?i)
                 (increase (total-cost) (boil-time ?a ?i))))

  (:action fry
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (stove ?p) (switched-on ?p) (on ?c ?p) (pan ?c) (in ?i ?c)
                       (fryable ?i) (fits ?i ?c))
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

  (:action brew
    :parameters (?a - actor ?i - item ?c - container ?p - appliance)
    :precondition (and (at ?a ?p) (coffee-machine ?p) (switched-on ?p) (on ?i ?p) (brewable ?i) (on ?c ?p)
                       (drinkware ?c) (empty ?c) (not (dirty ?c)))
    :effect (and (poured ?i ?c) (not (empty ?c))
                 (increase (total-cost) (brew-time ?a ?i))))

  (:action rinse
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?i) (rinsable ?i))
    :effect (and (rinsed ?i)
                 (increase (total-cost) (rinse-time ?a ?i))))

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

  ; ------------------------------------------------------------------ leftovers
  (:action throw-away
    :parameters (?a - actor ?i - item ?p - place)
    :precondition (and (at ?a ?p) (dustbin ?p) (holding ?a ?i) (leftover ?i))
    :effect (and (disposed ?i) (hand-free ?a) (not (holding ?a ?i))
                 (increase (total-cost) (throw-away-time ?a ?i))))

  (:action scrape
    :parameters (?a - actor ?i - item ?c - container ?p - place)
    :precondition (and (at ?a ?p) (dustbin ?p) (holding ?a ?c) (in ?i ?c) (leftover ?i))
    :effect (and (disposed ?i) (not (in ?i ?c)) (dirty ?c) (not (clean ?c))
                 (increase (total-cost) (scrape-time ?a ?i))))

  ; ------------------------------------------------------------------ dishes and laundry
  (:action wash-dish
    :parameters (?a - actor ?c - container ?p - place)
    :precondition (and (at ?a ?p) (sink ?p) (holding ?a ?c) (tableware ?c) (dirty ?c))
    :effect (and (not (dirty ?c)) (clean ?c)
                 (increase (total-cost) (wash-dish-time ?a ?c))))

  (:action wash-clothes
    :parameters (?a - actor ?i - clothes ?p - appliance)
    :precondition (and (at ?a ?p) (washer ?p) (on ?i ?p) (dirty ?i))
    :effect (and (not (dirty ?i)) (clean ?i) (wet ?i) (not (dry ?i))
                 (increase (total-cost) (wash-clothes-time ?a ?i))))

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

  ; ------------------------------------------------------------------ devices
  (:action charge
    :parameters (?a - actor ?i - electronics ?p - place)
    :precondition (and (at ?a ?p) (charger ?p) (on ?i ?p) (not (charged ?i)))
    :effect (and (charged ?i)
                 (increase (total-cost) (charge-time ?a ?i))))

  (:action dust
    :parameters (?a - actor ?i - electronics ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (holding ?a ?t) (duster ?t) (on ?i ?p) (can-place ?i ?p))
    :effect (and (dusted ?i)
                 (increase (total-cost) (dust-time ?a ?i))))

  ; ------------------------------------------------------------------ rooms
  (:action vacuum
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (vacuum-cleaner ?t))
    :effect (and (vacuumed ?r)
                 (increase (total-cost) (vacuum-time ?a ?r))))

  (:action mop
    :parameters (?a - actor ?r - room ?t - tool ?p - place)
    :precondition (and (at ?a ?p) (place-in ?p ?r) (holding ?a ?t) (mop-tool ?t))
    :effect (and (mopped ?r)
                 (increase (total-cost) (mop-time ?a ?r))))

  (:action extinguish
    :parameters (?a - actor ?p - place ?t - tool)
    :precondition (and (at ?a ?p) (on-fire ?p) (holding ?a ?t) (extinguisher ?t))
    :effect (and (not (on-fire ?p)) (extinguished ?p)
                 (increase (total-cost) (extinguish-time ?a ?p)))))
