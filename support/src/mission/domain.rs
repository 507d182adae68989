//! The seed's illustrative mission domain: photographs, soil samples and sweeps with a
//! side-looking sensor (the seed's `!Balayer`), written with the domain language.

htn::domain! {
    /// One or more rovers with payloads: a camera, a drill, a side-looking sensor.
    name: "mission",
    types: {
        /// A rover: the robot the path planner moves.
        Rover: robot,
        /// A point of interest (A, B, ...).
        Objective: place,
        /// An area to sweep (C, ...).
        Zone: zone,
        Camera,
        Drill,
        /// The seed's `capteur_lateral`.
        SideSensor,
    },
    predicates: {
        has_camera(Rover, Camera),
        has_drill(Rover, Drill),
        has_side_sensor(Rover, SideSensor),
        calibrated(SideSensor),
        photographed(Objective),
        sampled(Objective),
        /// The seed's `a_image_synthetique`.
        swept(Rover, Zone),
        /// A rover that takes point visits (a fleet's tasks).
        on_duty(Rover),
        visited(Objective),
    },
    functions: {
        /// A rover's charge: what goal selection budgets (`[mission.budget] energy`);
        /// motions spend `energy_per_metre`, photos and samples their own.
        energy(Rover),
    },
    tasks: [photo, sample, calibrate, sweep, visit, photo_at, sample_at, sweep_zone, survey_at, visit_at],
}

htn::operator! {
    /// Photograph `o`: 3 to 8 m away, facing it.
    pub photo(r: Rover, o: Objective) {
        pre: [has_camera(r, c)],
        attitude: [
            distance(r.pos, o.pos) in 3.0 m..=8.0 m,
            angle(r.pos, o.pos, r.heading) == 0 deg +- 10 deg,
        ],
        add: [photographed(o)],
        change: [decrease energy(r) by 1],
    }

    /// Take a soil sample at `o`: within a metre of it.
    pub sample(r: Rover, o: Objective) {
        pre: [has_drill(r, d)],
        attitude: [distance(r.pos, o.pos) <= 1.0 m],
        add: [sampled(o)],
        change: [decrease energy(r) by 3],
        cost: 5,
    }

    /// Calibrate the side-looking sensor (no motion).
    pub calibrate(r: Rover, s: SideSensor) {
        pre: [has_side_sensor(r, s), !calibrated(s)],
        add: [calibrated(s)],
        cost: 2,
    }

    /// The seed's `!Balayer`: 10 to 20 m from the zone, the zone abeam (90 degrees to the
    /// left), at full speed; then 10 s straight at constant heading and speed.
    #[name = "sweep"]
    pub sweep(r: Rover, z: Zone) {
        pre: [has_side_sensor(r, s), calibrated(s)],
        attitude: [
            distance(r.pos, z.pos) in 10.0..=20.0,
            angle(r.pos, z.pos, r.heading) == 90 deg,
            r.speed == r.max_speed,
        ],
        behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
        add: [swept(r, z)],
    }

    /// A point visit (a fleet's task): drive onto `o`, then serve it standing there for
    /// [`SERVICE`] seconds.
    pub visit(r: Rover, o: Objective) {
        pre: [on_duty(r)],
        attitude: [reach(r, o)],
        add: [visited(o)],
        duration: 5,
    }
}

/// Seconds a [`visit`] serves its place (its operator's `duration:`).
pub const SERVICE: f64 = 5.0;

htn::method! {
    /// A photograph of `o` by the nearest rover with a camera.
    pub photo_at(o: Objective) {
        done: { pre: [photographed(o)], tasks: [] },
        nearest_camera: {
            pre: [has_camera(r, _)],
            order_by: distance(r.pos, o.pos),
            tasks: [photo(r, o)],
        },
    }

    /// A soil sample at `o` by the nearest rover with a drill.
    pub sample_at(o: Objective) {
        done: { pre: [sampled(o)], tasks: [] },
        nearest_drill: {
            pre: [has_drill(r, _)],
            order_by: distance(r.pos, o.pos),
            tasks: [sample(r, o)],
        },
    }

    /// A sweep of `z` by the nearest rover with a side sensor, calibrating it first if
    /// needed.
    pub sweep_zone(z: Zone) {
        calibrated_sensor: {
            pre: [has_side_sensor(r, s), calibrated(s)],
            order_by: distance(r.pos, z.pos),
            tasks: [sweep(r, z)],
        },
        calibrate_first: {
            pre: [has_side_sensor(r, s), !calibrated(s)],
            order_by: distance(r.pos, z.pos),
            tasks: [calibrate(r, s), sweep(r, z)],
        },
    }

    /// A photograph and a soil sample of `o`, each by its own method: a task over tasks,
    /// so that a plan's tree has a level between its goals and its steps.
    pub survey_at(o: Objective) {
        photo_then_sample: { pre: [], tasks: [photo_at(o), sample_at(o)] },
    }

    /// A point visit of `o` by the nearest rover on duty.
    pub visit_at(o: Objective) {
        done: { pre: [visited(o)], tasks: [] },
        nearest_on_duty: {
            pre: [on_duty(r)],
            order_by: distance(r.pos, o.pos),
            tasks: [visit(r, o)],
        },
    }
}
