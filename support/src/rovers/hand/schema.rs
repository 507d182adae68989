//! The Rovers vocabulary written by hand (ids in the order of `support/src/rovers/vocabulary.rs`),
//! for the hand-written baseline of the hybrid domain.

use htn::prelude::*;

/// The object type `rover`.
pub const ROVER: ObjectType = ObjectType(0);
/// The object type `waypoint`.
pub const WAYPOINT: ObjectType = ObjectType(1);
/// The object type `store`.
pub const STORE: ObjectType = ObjectType(2);
/// The object type `camera`.
pub const CAMERA: ObjectType = ObjectType(3);
/// The object type `mode`.
pub const MODE: ObjectType = ObjectType(4);
/// The object type `lander`.
pub const LANDER: ObjectType = ObjectType(5);
/// The object type `objective`.
pub const OBJECTIVE: ObjectType = ObjectType(6);

/// The predicate `at`.
pub const AT: PredId = PredId(0);
/// The predicate `at_lander`.
pub const AT_LANDER: PredId = PredId(1);
/// The predicate `can_traverse`.
pub const CAN_TRAVERSE: PredId = PredId(2);
/// The predicate `equipped_for_soil_analysis`.
pub const EQUIPPED_FOR_SOIL_ANALYSIS: PredId = PredId(3);
/// The predicate `equipped_for_rock_analysis`.
pub const EQUIPPED_FOR_ROCK_ANALYSIS: PredId = PredId(4);
/// The predicate `equipped_for_imaging`.
pub const EQUIPPED_FOR_IMAGING: PredId = PredId(5);
/// The predicate `empty`.
pub const EMPTY: PredId = PredId(6);
/// The predicate `have_rock_analysis`.
pub const HAVE_ROCK_ANALYSIS: PredId = PredId(7);
/// The predicate `have_soil_analysis`.
pub const HAVE_SOIL_ANALYSIS: PredId = PredId(8);
/// The predicate `full`.
pub const FULL: PredId = PredId(9);
/// The predicate `calibrated`.
pub const CALIBRATED: PredId = PredId(10);
/// The predicate `supports`.
pub const SUPPORTS: PredId = PredId(11);
/// The predicate `available`.
pub const AVAILABLE: PredId = PredId(12);
/// The predicate `visible`.
pub const VISIBLE: PredId = PredId(13);
/// The predicate `have_image`.
pub const HAVE_IMAGE: PredId = PredId(14);
/// The predicate `communicated_soil_data`.
pub const COMMUNICATED_SOIL_DATA: PredId = PredId(15);
/// The predicate `communicated_rock_data`.
pub const COMMUNICATED_ROCK_DATA: PredId = PredId(16);
/// The predicate `communicated_image_data`.
pub const COMMUNICATED_IMAGE_DATA: PredId = PredId(17);
/// The predicate `at_soil_sample`.
pub const AT_SOIL_SAMPLE: PredId = PredId(18);
/// The predicate `at_rock_sample`.
pub const AT_ROCK_SAMPLE: PredId = PredId(19);
/// The predicate `visible_from`.
pub const VISIBLE_FROM: PredId = PredId(20);
/// The predicate `store_of`.
pub const STORE_OF: PredId = PredId(21);
/// The predicate `calibration_target`.
pub const CALIBRATION_TARGET: PredId = PredId(22);
/// The predicate `on_board`.
pub const ON_BOARD: PredId = PredId(23);
/// The predicate `channel_free`.
pub const CHANNEL_FREE: PredId = PredId(24);
/// The predicate `visited`.
pub const VISITED: PredId = PredId(25);
/// The predicate `in_sun`.
pub const IN_SUN: PredId = PredId(26);
/// The predicate `next_hop`.
pub const NEXT_HOP: PredId = PredId(27);

const fn p(name: &'static str, params: &'static [ObjectType]) -> PredicateDecl {
    PredicateDecl { name, params }
}

/// The types and predicates.
pub static SCHEMA: Schema = Schema {
    constants: &[],
    name: "rover",
    types: &[
        TypeDecl { name: "rover", parent: None, concept: Some(Concept::Robot) },
        TypeDecl { name: "waypoint", parent: None, concept: Some(Concept::Place) },
        TypeDecl { name: "store", parent: None, concept: None },
        TypeDecl { name: "camera", parent: None, concept: None },
        TypeDecl { name: "mode", parent: None, concept: None },
        TypeDecl { name: "lander", parent: None, concept: None },
        TypeDecl { name: "objective", parent: None, concept: None },
    ],
    predicates: &[
        p("at", &[ROVER, WAYPOINT]),
        p("at_lander", &[LANDER, WAYPOINT]),
        p("can_traverse", &[ROVER, WAYPOINT, WAYPOINT]),
        p("equipped_for_soil_analysis", &[ROVER]),
        p("equipped_for_rock_analysis", &[ROVER]),
        p("equipped_for_imaging", &[ROVER]),
        p("empty", &[STORE]),
        p("have_rock_analysis", &[ROVER, WAYPOINT]),
        p("have_soil_analysis", &[ROVER, WAYPOINT]),
        p("full", &[STORE]),
        p("calibrated", &[CAMERA, ROVER]),
        p("supports", &[CAMERA, MODE]),
        p("available", &[ROVER]),
        p("visible", &[WAYPOINT, WAYPOINT]),
        p("have_image", &[ROVER, OBJECTIVE, MODE]),
        p("communicated_soil_data", &[WAYPOINT]),
        p("communicated_rock_data", &[WAYPOINT]),
        p("communicated_image_data", &[OBJECTIVE, MODE]),
        p("at_soil_sample", &[WAYPOINT]),
        p("at_rock_sample", &[WAYPOINT]),
        p("visible_from", &[OBJECTIVE, WAYPOINT]),
        p("store_of", &[STORE, ROVER]),
        p("calibration_target", &[CAMERA, OBJECTIVE]),
        p("on_board", &[CAMERA, ROVER]),
        p("channel_free", &[LANDER]),
        p("visited", &[ROVER, WAYPOINT]),
        p("in_sun", &[WAYPOINT]),
        p("next_hop", &[ROVER, WAYPOINT, WAYPOINT, WAYPOINT]),
    ],
};
