//! `gvcover serve`: a live explorer of a scenario, served over HTTP on 127.0.0.1 only.
//!
//! [`Explorer`] answers requests without any network (so it is tested directly); [`serve`] puts
//! it behind `tiny_http`. The API is JSON over HTTP (a contract, described in the README):
//!
//! - `GET /` — the explorer page (the replay's page, live);
//! - `GET /scenario` — the scenario as JSON (the fields of its scenario file), with `agents` as
//!   a list of states in the form of `summary.json`'s agents: `{position, pan_deg, tilt_deg,
//!   half_fov_deg}` for PTZ cameras, `{position, radius}` for disks;
//! - `POST /evaluate` with `{"agents": [...]}` in that form — exactly the JSON `gvcover eval
//!   --json` prints for that state ([`crate::eval_json`], the same code);
//! - `POST /step` with `{"agents": [...]}` (or `{}` for the last state evaluated) — one step of
//!   the scenario's law from that state: `{"agents": [...]}`.
//!
//! A state is checked as a scenario file is: the agents are written into the scenario's own
//! file ([`Scenario::to_toml`]) and read back with [`Scenario::parse`], so an out-of-limit state
//! gets the messages of the command (without the line and column of that generated file). Bad
//! requests (malformed JSON, a wrong number of agents, out-of-limit states, bodies over
//! [`MAX_BODY_BYTES`]) get status 400 and `{"error": "..."}`; the server keeps serving.

use std::io::Read;
use std::net::SocketAddr;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use serde_json::{Value as Json, json};
use thiserror::Error;
use toml::Value as Toml;

use crate::problem::error_chain as chain;
use crate::simulate::agent_states;
use crate::{RunError, Scenario, ScenarioError, Simulation, eval_json};

/// The largest request body accepted, bytes (8 MiB).
pub const MAX_BODY_BYTES: usize = 8 * 1024 * 1024;

/// Why the server could not run.
#[derive(Debug, Error)]
pub enum ServeError {
    /// The address could not be bound (the port is taken, or not allowed). Remedy: choose another
    /// `--port`, or none for a free one.
    #[error("cannot listen on {address}: {message}")]
    Bind {
        /// The address asked for.
        address: String,
        /// What the system said.
        message: String,
    },
}

/// A response: status, content type and body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Answer {
    /// HTTP status code.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: &'static str,
    /// The body.
    pub body: String,
}

impl Answer {
    fn json(status: u16, body: String) -> Self {
        Self {
            status,
            content_type: "application/json",
            body,
        }
    }

    fn error(status: u16, message: &str) -> Self {
        Self::json(status, format!("{}\n", json!({ "error": message })))
    }
}

/// A request the explorer refuses: the message of its 400 answer.
struct BadRequest(String);

/// The explorer of one scenario: its page, its API and the last state evaluated.
#[derive(Debug, Clone)]
pub struct Explorer {
    /// The scenario as served (its agents are the last state evaluated or stepped).
    current: Scenario,
    /// The scenario file's document, whose agents a request replaces.
    document: toml::Table,
    /// The scenario's name, for the messages' file name.
    file: String,
}

/// The message of a scenario error without the generated file's name, line and column.
fn problems_text(e: &ScenarioError) -> String {
    match e {
        ScenarioError::Invalid { problems, .. } => problems
            .iter()
            .map(|p| {
                let mut p = p.clone();
                (p.line, p.column) = (None, None);
                p.to_string()
            })
            .collect::<Vec<_>>()
            .join("\n"),
        other => other.to_string(),
    }
}

/// A JSON value as a TOML value (numbers, strings, booleans, arrays and tables; no `null`).
fn to_toml(path: &str, v: &Json) -> Result<Toml, BadRequest> {
    Ok(match v {
        Json::Null => {
            return Err(BadRequest(format!("{path}: null is not a value")));
        }
        Json::Bool(b) => Toml::Boolean(*b),
        Json::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => Toml::Integer(i),
            (None, Some(f)) => Toml::Float(f),
            _ => return Err(BadRequest(format!("{path} = {n}: not a number"))),
        },
        Json::String(s) => Toml::String(s.clone()),
        Json::Array(a) => Toml::Array(
            a.iter()
                .enumerate()
                .map(|(k, x)| to_toml(&format!("{path}[{k}]"), x))
                .collect::<Result<_, _>>()?,
        ),
        Json::Object(o) => Toml::Table(
            o.iter()
                .map(|(k, x)| Ok((k.clone(), to_toml(&format!("{path}.{k}"), x)?)))
                .collect::<Result<_, _>>()?,
        ),
    })
}

impl Explorer {
    /// The explorer of `scenario`, at its agents' states.
    pub fn new(scenario: Scenario) -> Self {
        let document = toml::from_str::<toml::Table>(&scenario.to_toml()).unwrap_or_default();
        let file = format!("{}.toml", scenario.name());
        Self {
            current: scenario,
            document,
            file,
        }
    }

    /// The scenario with its agents as last evaluated or stepped.
    pub fn scenario(&self) -> &Scenario {
        &self.current
    }

    /// The explorer page: the replay's page in live mode.
    pub fn page(&self) -> String {
        let mut data = String::from("{\"mode\":\"live\",");
        crate::replay::common_json(&mut data, &self.current);
        data.push_str("\"quantum\":1,\"origin\":[0,0]}");
        crate::replay::page(&data)
    }

    /// `GET /scenario`.
    fn scenario_json(&self) -> Json {
        let mut doc = serde_json::to_value(&self.document).unwrap_or(Json::Null);
        let agents = serde_json::to_value(agent_states(self.current.swarm())).unwrap_or(Json::Null);
        if let Json::Object(map) = &mut doc {
            map.insert("agents".into(), agents);
        }
        doc
    }

    /// The scenario with the agents of a request body `{"agents": [...]}`, checked as a scenario
    /// file is; `None` when the body has no `agents`.
    fn state_of(&self, body: &[u8]) -> Result<Option<Scenario>, BadRequest> {
        let text = std::str::from_utf8(body)
            .map_err(|_| BadRequest("the request body is not UTF-8".into()))?;
        let value: Json = if text.trim().is_empty() {
            json!({})
        } else {
            serde_json::from_str(text).map_err(|e| BadRequest(format!("malformed JSON: {e}")))?
        };
        let Json::Object(map) = &value else {
            return Err(BadRequest(
                "the request body must be a JSON object {\"agents\": [...]}".into(),
            ));
        };
        if let Some(k) = map.keys().find(|k| k.as_str() != "agents") {
            return Err(BadRequest(format!(
                "{k}: unknown field; the request body is {{\"agents\": [...]}}"
            )));
        }
        let Some(agents) = map.get("agents") else {
            return Ok(None);
        };
        let Json::Array(agents) = agents else {
            return Err(BadRequest("agents: must be a list of agent states".into()));
        };
        let expected = self.current.swarm().len();
        if agents.len() != expected {
            return Err(BadRequest(format!(
                "agents: expected {expected} agents (the scenario's), got {}",
                agents.len()
            )));
        }
        let mut document = self.document.clone();
        let Some(Toml::Array(base)) = document.get_mut("agents") else {
            return Err(BadRequest("the scenario has no agents".into()));
        };
        for (i, (slot, given)) in base.iter_mut().zip(agents).enumerate() {
            let Json::Object(fields) = given else {
                return Err(BadRequest(format!("agents[{i}]: must be an object")));
            };
            let Toml::Table(table) = slot else {
                continue;
            };
            for (k, v) in fields {
                table.insert(k.clone(), to_toml(&format!("agents[{i}].{k}"), v)?);
            }
        }
        let text = toml::to_string(&document)
            .map_err(|e| BadRequest(format!("cannot write the state as a scenario: {e}")))?;
        Scenario::parse(&text, Path::new(&self.file))
            .map(Some)
            .map_err(|e| BadRequest(problems_text(&e)))
    }

    fn evaluate(&mut self, body: &[u8]) -> Result<Answer, BadRequest> {
        let scenario = self.state_of(body)?.unwrap_or_else(|| self.current.clone());
        match eval_json(&scenario) {
            Ok(mut text) => {
                text.push('\n');
                self.current = scenario;
                Ok(Answer::json(200, text))
            }
            Err(e) => Ok(Answer::error(500, &chain(&e))),
        }
    }

    fn step(&mut self, body: &[u8]) -> Result<Answer, BadRequest> {
        let scenario = self.state_of(body)?.unwrap_or_else(|| self.current.clone());
        // One step of the law, with the code of `gvcover run` (`Simulation`).
        let stepped = Simulation::new(&scenario).and_then(|mut sim| {
            sim.step()?;
            Ok(sim.current_scenario())
        });
        match stepped {
            Ok(next) => {
                self.current = next;
                let agents = agent_states(self.current.swarm());
                Ok(Answer::json(
                    200,
                    format!("{}\n", json!({ "agents": agents })),
                ))
            }
            Err(e @ RunError::NoControl) => Err(BadRequest(e.to_string())),
            Err(e) => Ok(Answer::error(500, &chain(&e))),
        }
    }

    /// Answers one request. `body` is at most [`MAX_BODY_BYTES`] long; the caller refuses longer
    /// ones with [`Explorer::too_large`].
    pub fn handle(&mut self, method: &str, url: &str, body: &[u8]) -> Answer {
        let path = url.split('?').next().unwrap_or("");
        let result = match (method, path) {
            ("GET", "/" | "/index.html") => Ok(Answer {
                status: 200,
                content_type: "text/html; charset=utf-8",
                body: self.page(),
            }),
            ("GET", "/scenario") => Ok(Answer::json(200, format!("{}\n", self.scenario_json()))),
            ("POST", "/evaluate") => self.evaluate(body),
            ("POST", "/step") => self.step(body),
            (_, "/" | "/index.html" | "/scenario" | "/evaluate" | "/step") => {
                return Answer::error(405, &format!("{method} {path}: method not allowed"));
            }
            _ => return Answer::error(404, &format!("{path}: not found")),
        };
        result.unwrap_or_else(|BadRequest(message)| Answer::error(400, &message))
    }

    /// The answer to a body over [`MAX_BODY_BYTES`].
    pub fn too_large() -> Answer {
        Answer::error(
            400,
            &format!("the request body exceeds {MAX_BODY_BYTES} bytes (8 MiB)"),
        )
    }
}

fn respond(request: tiny_http::Request, answer: Answer) {
    let mut response =
        tiny_http::Response::from_string(answer.body).with_status_code(answer.status);
    if let Ok(h) = tiny_http::Header::from_bytes(&b"Content-Type"[..], answer.content_type) {
        response.add_header(h);
    }
    // A client that went away is not the server's failure.
    let _ = request.respond(response);
}

/// Serves `explorer` on `127.0.0.1:port` (a free port for 0) until `stop` becomes true; calls
/// `ready` with the bound address first.
pub fn serve(
    mut explorer: Explorer,
    port: u16,
    stop: &AtomicBool,
    ready: &mut dyn FnMut(SocketAddr),
) -> Result<(), ServeError> {
    let address = format!("127.0.0.1:{port}");
    let server = tiny_http::Server::http(&address).map_err(|e| ServeError::Bind {
        address: address.clone(),
        message: e.to_string(),
    })?;
    if let Some(bound) = server.server_addr().to_ip() {
        ready(bound);
    }
    while !stop.load(Ordering::SeqCst) {
        let mut request = match server.recv_timeout(Duration::from_millis(100)) {
            Ok(Some(r)) => r,
            Ok(None) => continue,
            // A failed accept concerns one connection; keep serving.
            Err(_) => continue,
        };
        if request.body_length().is_some_and(|n| n > MAX_BODY_BYTES) {
            respond(request, Explorer::too_large());
            continue;
        }
        let mut body = Vec::new();
        let read = request
            .as_reader()
            .take(MAX_BODY_BYTES as u64 + 1)
            .read_to_end(&mut body);
        let answer = if read.is_err() {
            Answer::error(400, "cannot read the request body")
        } else if body.len() > MAX_BODY_BYTES {
            Explorer::too_large()
        } else {
            let method = request.method().as_str().to_owned();
            let url = request.url().to_owned();
            // A panic is a bug; it costs one answer, not the server.
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                explorer.handle(&method, &url, &body)
            }))
            .unwrap_or_else(|_| Answer::error(500, "internal error (a bug): please report it"))
        };
        respond(request, answer);
    }
    Ok(())
}
