//! The interface between the planners: every message logged and counted.
//!
//! [`Logged`] wraps any [`PathPlanner`] and records each request with its answer, so a run
//! can be saved (the log is `serde`-serialisable, e.g. as JSON), inspected or replayed,
//! and the request counts reported come from the log itself.

use serde::{Deserialize, Serialize};

use crate::path_planner::{Answer, Impossible, PathPlanner};
use crate::request::{
    ActionRef, AttitudeRequest, BehaviourRequest, InformationRequest, RequestKind, SystemRequest,
};
use crate::symbol::{Objects, Sym};
use crate::task::DisplayTask;
use crate::vocabulary::Constraint;

/// What the path planner answered.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply {
    /// A planning request was satisfied by a motion.
    Satisfied {
        /// Length of the motion.
        length: f64,
        /// Duration of the motion.
        duration: f64,
        /// Cost added to the plan.
        cost: f64,
    },
    /// A system request was taken note of.
    Noted,
    /// An information request was answered.
    Measured {
        /// The measured value.
        value: f64,
    },
    /// The request was refused.
    Impossible(Impossible),
}

/// One request and its reply.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Message {
    /// Order of the message in the run, from 0.
    pub seq: u64,
    /// The kind of request.
    pub kind: RequestKind,
    /// The agent's name (planning requests).
    pub agent: Option<String>,
    /// The action, `(name arg ...)` (planning requests).
    pub action: Option<String>,
    /// The constraints of the request (the measured quantity, for information).
    pub constraints: Vec<Constraint>,
    /// For attitude requests: the behaviour constraints that will follow.
    pub then: Vec<Constraint>,
    /// The reply.
    pub reply: Reply,
}

/// Counts of messages by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Attitude requests.
    pub attitude: u64,
    /// Behaviour requests.
    pub behaviour: u64,
    /// Information requests.
    pub information: u64,
    /// System requests.
    pub system: u64,
    /// Requests refused.
    pub impossible: u64,
}

impl Counts {
    /// Planning requests (attitude and behaviour): the seed's "task -> path requests".
    pub fn planning(&self) -> u64 {
        self.attitude + self.behaviour
    }
}

/// The log of a run: the object names (constraints refer to objects by index) and every
/// message in order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MessageLog {
    /// Object names, indexed by [`Sym`].
    pub objects: Vec<String>,
    /// The messages.
    pub messages: Vec<Message>,
}

impl MessageLog {
    /// Counts the messages by kind.
    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        for m in &self.messages {
            match m.kind {
                RequestKind::Attitude => c.attitude += 1,
                RequestKind::Behaviour => c.behaviour += 1,
                RequestKind::Information => c.information += 1,
                RequestKind::System => c.system += 1,
            }
            c.impossible += u64::from(matches!(m.reply, Reply::Impossible(_)));
        }
        c
    }
}

/// A path planner whose every message is logged.
#[derive(Debug)]
pub struct Logged<P> {
    /// The path planner answering.
    pub inner: P,
    /// What was said.
    pub log: MessageLog,
    objects: Objects,
}

impl<P: PathPlanner> Logged<P> {
    /// Logs the messages to `inner`, naming objects as in `objects`.
    pub fn new(inner: P, objects: &Objects) -> Self {
        let log = MessageLog {
            objects: objects.iter().map(|s| objects.name(s).to_owned()).collect(),
            messages: Vec::new(),
        };
        Self { inner, log, objects: objects.clone() }
    }

    fn name(&self, sym: Sym) -> Option<String> {
        (sym != Sym::NONE).then(|| self.objects.name(sym).to_owned())
    }

    fn action(&self, action: &ActionRef) -> String {
        DisplayTask { name: action.name, args: &action.args, objects: &self.objects }.to_string()
    }

    fn record(
        &mut self,
        kind: RequestKind,
        agent: Sym,
        action: Option<&ActionRef>,
        constraints: &[Constraint],
        then: &[Constraint],
        reply: Reply,
    ) {
        let message = Message {
            seq: self.log.messages.len() as u64,
            kind,
            agent: self.name(agent),
            action: action.map(|a| self.action(a)),
            constraints: constraints.to_vec(),
            then: then.to_vec(),
            reply,
        };
        self.log.messages.push(message);
    }
}

fn reply_of<G, Path>(answer: &Result<crate::path_planner::Satisfied<G, Path>, Impossible>) -> Reply {
    match answer {
        Ok(done) => Reply::Satisfied {
            length: done.motion.length,
            duration: done.motion.duration,
            cost: done.motion.cost,
        },
        Err(reason) => Reply::Impossible(reason.clone()),
    }
}

impl<P: PathPlanner> PathPlanner for Logged<P> {
    type Geometry = P::Geometry;
    type Path = P::Path;

    const NAME: &'static str = P::NAME;

    fn check_operator(
        &self,
        form: &crate::contract::OperatorForm<'_>,
    ) -> Vec<crate::contract::ConstraintRefusal> {
        self.inner.check_operator(form)
    }

    fn attitude(&mut self, geometry: &Self::Geometry, request: &AttitudeRequest) -> Answer<Self> {
        let answer = self.inner.attitude(geometry, request);
        let reply = reply_of(&answer);
        self.record(
            RequestKind::Attitude,
            request.agent,
            Some(&request.action),
            &request.constraints,
            &request.then,
            reply,
        );
        answer
    }

    fn behaviour(&mut self, geometry: &Self::Geometry, request: &BehaviourRequest) -> Answer<Self> {
        let answer = self.inner.behaviour(geometry, request);
        let reply = reply_of(&answer);
        self.record(
            RequestKind::Behaviour,
            request.agent,
            Some(&request.action),
            &request.constraints,
            &[],
            reply,
        );
        answer
    }

    fn information(
        &mut self,
        geometry: &Self::Geometry,
        request: &InformationRequest,
    ) -> Result<f64, Impossible> {
        let answer = self.inner.information(geometry, request);
        let reply = match &answer {
            Ok(value) => Reply::Measured { value: *value },
            Err(reason) => Reply::Impossible(reason.clone()),
        };
        let constraint = Constraint::within(
            request.quantity,
            crate::vocabulary::Interval::new(f64::NEG_INFINITY, f64::INFINITY),
        );
        self.record(RequestKind::Information, Sym::NONE, None, &[constraint], &[], reply);
        answer
    }

    fn system(&mut self, request: &SystemRequest) {
        self.inner.system(request);
        let action = match request {
            SystemRequest::NextStep { action, .. } => Some(action),
            SystemRequest::Init | SystemRequest::Finalise { .. } => None,
        };
        self.record(RequestKind::System, Sym::NONE, action, &[], &[], Reply::Noted);
    }
}
