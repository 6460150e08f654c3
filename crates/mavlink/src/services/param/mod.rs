//! The parameter service: the PARAM protocol over the world's
//! parameters ([`table`]) and the MAVLink layer's own ([`own`]).
//! PARAM_REQUEST_LIST answers every parameter with its index and count,
//! PARAM_REQUEST_READ one (by index, or by id when the index is −1),
//! PARAM_SET changes one while the vehicle flies and answers with its new
//! value (to every client, as PX4 does). A set that is refused (unknown
//! name, out of range) is answered with the unchanged value and a
//! STATUSTEXT saying why.

pub mod own;
pub mod table;

use mavlink::dialects::common::{
    MavMessage, MavParamType, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA, PARAM_VALUE_DATA,
};

use crate::services::param::table::{MavParam, decode, table};
use crate::services::{Client, Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, Reply};

/// What a read of the world's parameters is for.
#[derive(Debug, Clone)]
pub(crate) enum Wants {
    /// PARAM_REQUEST_LIST: all of them.
    List,
    /// PARAM_REQUEST_READ by index or id (to every client when
    /// `broadcast`: a changed value).
    One {
        index: i16,
        id: String,
        broadcast: bool,
    },
    /// PARAM_SET: the parameter looked up, then set.
    Lookup {
        id: String,
        value: f32,
        kind: MavParamType,
    },
}

/// What an answer of the world is for.
#[derive(Debug, Clone)]
pub(crate) enum Then {
    /// The parameters, read for `to`.
    Table { to: Client, wants: Wants },
    /// A PARAM_SET of `id`, done.
    Set { to: Client, id: String },
}

/// The parameter service.
#[derive(Debug)]
pub(crate) struct ParamService {
    /// The table as last read.
    table: Vec<MavParam>,
    waiting: Waiting<Then>,
}

fn id_of(chars: &[u8]) -> String {
    let end = chars.iter().position(|&c| c == 0).unwrap_or(chars.len());
    String::from_utf8_lossy(&chars[..end]).into_owned()
}

fn value(entry: &MavParam, index: usize, count: usize) -> MavMessage {
    MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
        param_value: entry.value,
        param_count: count as u16,
        param_index: index as u16,
        param_id: entry.id.as_str().into(),
        param_type: entry.mav_type(),
    })
}

impl ParamService {
    pub(crate) fn new() -> Self {
        Self {
            table: Vec::new(),
            waiting: Waiting::new(Key::Param),
        }
    }

    /// Reads the world's parameters for `to`.
    fn read(&mut self, io: &Io<'_>, to: Client, wants: Wants) {
        self.waiting
            .ask(io, Command::Parameters, Then::Table { to, wants });
    }

    /// PARAM_REQUEST_LIST.
    pub(crate) fn request_list(&mut self, from: Client, io: &mut Io<'_>) {
        self.read(io, from, Wants::List);
    }

    /// PARAM_REQUEST_READ.
    pub(crate) fn request_read(
        &mut self,
        from: Client,
        m: &PARAM_REQUEST_READ_DATA,
        io: &mut Io<'_>,
    ) {
        let wants = Wants::One {
            index: m.param_index,
            id: id_of(&m.param_id[..]),
            broadcast: false,
        };
        self.read(io, from, wants);
    }

    /// PARAM_SET: the layer's own are set here, the world's once looked up.
    pub(crate) fn set(&mut self, from: Client, m: &PARAM_SET_DATA, io: &mut Io<'_>) {
        let id = id_of(&m.param_id[..]);
        if own::owns(&id) {
            let ok = own::set(io.settings, &id, m.param_value, m.param_type);
            if let Err(e) = &ok {
                io.warn(&format!("PARAM_SET refused: {e}"));
            }
            let wants = Wants::One {
                index: -1,
                id,
                broadcast: ok.is_ok(),
            };
            self.read(io, from, wants);
        } else {
            let wants = Wants::Lookup {
                id,
                value: m.param_value,
                kind: m.param_type,
            };
            self.read(io, from, wants);
        }
    }

    /// The table of the world's `parameters` and the layer's own; false
    /// (said when an error) when the answer has none.
    fn refresh(&mut self, result: Result<Reply, CommandError>, io: &mut Io<'_>) -> bool {
        match result {
            Ok(Reply::Parameters { parameters }) => {
                self.table = table(&parameters, &own::entries(io.settings));
                true
            }
            Ok(_) => false,
            Err(e) => {
                io.warn(&format!("parameters: {e}"));
                false
            }
        }
    }

    fn listed(&mut self, to: Client, io: &mut Io<'_>) {
        let n = self.table.len();
        for (i, e) in self.table.iter().enumerate() {
            io.reply(to, &value(e, i, n));
        }
    }

    fn one(&mut self, to: Client, index: i16, id: &str, broadcast: bool, io: &mut Io<'_>) {
        let n = self.table.len();
        let found = if index >= 0 {
            usize::try_from(index).ok().filter(|&i| i < n)
        } else {
            self.table.iter().position(|e| e.id == id)
        };
        if let Some(i) = found {
            let m = value(&self.table[i], i, n);
            if broadcast {
                io.broadcast(&m);
            } else {
                io.reply(to, &m);
            }
        }
    }

    fn looked_up(&mut self, to: Client, id: String, v: f32, kind: MavParamType, io: &mut Io<'_>) {
        let Some(i) = self.table.iter().position(|e| e.id == id) else {
            io.warn(&format!(
                "PARAM_SET refused: {id} is not a parameter of this vehicle"
            ));
            return;
        };
        let entry = &self.table[i];
        match decode(entry, v, kind) {
            Ok(v) => {
                let set = Command::SetParameter {
                    name: entry.world.clone(),
                    value: v,
                };
                self.waiting.ask(io, set, Then::Set { to, id });
            }
            Err(e) => {
                io.warn(&format!("PARAM_SET refused: {e}"));
                let m = value(entry, i, self.table.len());
                io.reply(to, &m);
            }
        }
    }
}

impl Service for ParamService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        let Some(then) = self.waiting.take(ticket) else {
            return;
        };
        match then {
            Then::Set { to, id } => {
                // Read the parameters back: the new value goes to every
                // client, the unchanged one (refused) to the client that
                // asked.
                let broadcast = match &result {
                    Ok(_) => true,
                    Err(e) => {
                        io.warn(&format!("PARAM_SET refused: {e}"));
                        false
                    }
                };
                let wants = Wants::One {
                    index: -1,
                    id,
                    broadcast,
                };
                self.read(io, to, wants);
            }
            Then::Table { to, wants } => {
                if !self.refresh(result, io) {
                    return;
                }
                match wants {
                    Wants::List => self.listed(to, io),
                    Wants::One {
                        index,
                        id,
                        broadcast,
                    } => self.one(to, index, &id, broadcast, io),
                    Wants::Lookup { id, value, kind } => self.looked_up(to, id, value, kind, io),
                }
            }
        }
    }
}
