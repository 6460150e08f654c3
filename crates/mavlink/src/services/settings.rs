//! The MAVLink layer's own settings — what the layer itself decides rather
//! than the world — with PX4's defaults. The parameter service shows and
//! sets them as PX4's parameters (`NAV_DLL_ACT`, `COM_DL_LOSS_T`:
//! [`crate::services::param::own`]); the data-link service acts on them.

/// What a lost data link does (`NAV_DLL_ACT`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinkLossAction {
    /// Nothing (0, PX4's default).
    Nothing,
    /// Hold where it is (1).
    Hold,
    /// Return to launch (2).
    Return,
    /// Land where it is (3).
    Land,
}

impl LinkLossAction {
    /// In `NAV_DLL_ACT`'s order: the index is the parameter's value.
    pub(crate) const ALL: [Self; 4] = [Self::Nothing, Self::Hold, Self::Return, Self::Land];
}

/// The layer's own settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Settings {
    /// What a lost data link does (`NAV_DLL_ACT`).
    pub(crate) link_loss_action: LinkLossAction,
    /// The link is lost after this long without a message from any client
    /// (`COM_DL_LOSS_T`), simulated s.
    pub(crate) link_loss_time: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            link_loss_action: LinkLossAction::Nothing,
            link_loss_time: 10.0,
        }
    }
}
