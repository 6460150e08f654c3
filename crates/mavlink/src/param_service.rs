//! The PARAM protocol over the live session's parameters ([`crate::params`]):
//! PARAM_REQUEST_LIST answers every parameter with its index and count,
//! PARAM_REQUEST_READ one (by index, or by id when the index is −1),
//! PARAM_SET changes one while the vehicle flies and answers with its new
//! value (to every client, as PX4 does). A set that is refused (unknown
//! name, out of range) is answered with the unchanged value and a
//! STATUSTEXT saying why.

use mavlink::dialects::common::{
    MavMessage, MavParamType, MavSeverity, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA,
    PARAM_VALUE_DATA,
};
use quatcopter_world::{Command, CommandError, Reply};

use crate::params::{self, Entry};
use crate::protocol::{Ctx, From, Protocol};

fn id_of(chars: &[u8]) -> String {
    let end = chars.iter().position(|&c| c == 0).unwrap_or(chars.len());
    String::from_utf8_lossy(&chars[..end]).into_owned()
}

impl Protocol {
    /// The layer's own parameters.
    fn own(&self) -> Vec<Entry> {
        vec![
            params::own_int("NAV_DLL_ACT", self.dll_act, 3),
            params::own_real("COM_DL_LOSS_T", self.dll_time),
        ]
    }

    fn value(entry: &Entry, index: usize, count: usize) -> MavMessage {
        MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: entry.value,
            param_count: count as u16,
            param_index: index as u16,
            param_id: entry.id.as_str().into(),
            param_type: entry.mav_type(),
        })
    }

    fn refresh(&mut self, result: Result<Reply, CommandError>) -> bool {
        match result {
            Ok(Reply::Parameters { parameters }) => {
                self.params = params::table(&parameters, &self.own());
                true
            }
            Ok(_) => false,
            Err(e) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("parameters: {e}"),
                );
                false
            }
        }
    }

    pub(crate) fn param_request_list(&mut self, from: From) {
        self.submit(Command::Parameters, Ctx::ParamList { to: from });
    }

    pub(crate) fn param_list_answered(&mut self, to: From, result: Result<Reply, CommandError>) {
        if !self.refresh(result) {
            return;
        }
        let table = self.params.clone();
        for (i, e) in table.iter().enumerate() {
            self.reply(to, &Self::value(e, i, table.len()));
        }
    }

    pub(crate) fn param_request_read(&mut self, from: From, m: &PARAM_REQUEST_READ_DATA) {
        self.submit(
            Command::Parameters,
            Ctx::ParamRead {
                to: from,
                index: m.param_index,
                id: id_of(&m.param_id[..]),
                broadcast: false,
            },
        );
    }

    pub(crate) fn param_read_answered(
        &mut self,
        to: From,
        index: i16,
        id: &str,
        broadcast: bool,
        result: Result<Reply, CommandError>,
    ) {
        if !self.refresh(result) {
            return;
        }
        let n = self.params.len();
        let found = if index >= 0 {
            usize::try_from(index).ok().filter(|&i| i < n)
        } else {
            self.params.iter().position(|e| e.id == id)
        };
        if let Some(i) = found {
            let m = Self::value(&self.params[i], i, n);
            if broadcast {
                self.broadcast(&m);
            } else {
                self.reply(to, &m);
            }
        }
    }

    pub(crate) fn param_set(&mut self, from: From, m: &PARAM_SET_DATA) {
        let id = id_of(&m.param_id[..]);
        // The layer's own are set here.
        match id.as_str() {
            "NAV_DLL_ACT" | "COM_DL_LOSS_T" => {
                let own = self.own();
                let entry = own.iter().find(|e| e.id == id).expect("an own parameter");
                let ok = match params::decode(entry, m.param_value, m.param_type) {
                    Ok(quatcopter_world::ParamValue::Choice(c)) => {
                        self.dll_act = c.parse().unwrap_or(0);
                        Ok(())
                    }
                    Ok(quatcopter_world::ParamValue::Number(v)) if v > 0.0 && v <= 3600.0 => {
                        self.dll_time = v;
                        Ok(())
                    }
                    Ok(v) => Err(format!("{id} must be in (0, 3600] s, got {v:?}")),
                    Err(e) => Err(e),
                };
                if let Err(e) = &ok {
                    self.say(
                        MavSeverity::MAV_SEVERITY_WARNING,
                        &format!("PARAM_SET refused: {e}"),
                    );
                }
                self.submit(
                    Command::Parameters,
                    Ctx::ParamRead {
                        to: from,
                        index: -1,
                        id,
                        broadcast: ok.is_ok(),
                    },
                );
            }
            _ => self.submit(
                Command::Parameters,
                Ctx::ParamLookup {
                    to: from,
                    id,
                    value: m.param_value,
                    kind: m.param_type,
                },
            ),
        }
    }

    pub(crate) fn param_lookup_answered(
        &mut self,
        to: From,
        id: &str,
        value: f32,
        kind: MavParamType,
        result: Result<Reply, CommandError>,
    ) {
        if !self.refresh(result) {
            return;
        }
        let Some(entry) = self.params.iter().find(|e| e.id == id).cloned() else {
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                &format!("PARAM_SET refused: {id} is not a parameter of this vehicle"),
            );
            return;
        };
        match params::decode(&entry, value, kind) {
            Ok(v) => self.submit(
                Command::SetParameter {
                    name: entry.live.clone(),
                    value: v,
                },
                Ctx::ParamSet {
                    to,
                    id: id.to_owned(),
                },
            ),
            Err(e) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("PARAM_SET refused: {e}"),
                );
                let i = self.params.iter().position(|e| e.id == id).unwrap_or(0);
                let m = Self::value(&entry, i, self.params.len());
                self.reply(to, &m);
            }
        }
    }

    pub(crate) fn param_set_answered(
        &mut self,
        to: From,
        id: &str,
        result: Result<Reply, CommandError>,
    ) {
        // Read the parameters back: the new value goes to every client, the
        // unchanged one (refused) to the client that asked.
        let broadcast = match &result {
            Ok(_) => true,
            Err(e) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("PARAM_SET refused: {e}"),
                );
                false
            }
        };
        self.submit(
            Command::Parameters,
            Ctx::ParamRead {
                to,
                index: -1,
                id: id.to_owned(),
                broadcast,
            },
        );
    }
}
