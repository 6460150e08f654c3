//! What the environments fly: the batch engine (voltages) or a set of
//! caller-stepped runs (`quatcopter_core::sim::Run`, one per vehicle) for
//! the modes that enter the cascade at a setpoint, and what both show the
//! observation ([`Fleet`]).

use nalgebra::{Vector3, Vector4};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::{Run, Sample, Simulation, Status};
use quatcopter_core::trajectory::{PathPoint, RatesPoint, Reference, Trajectory, VelocityPoint};
use rayon::prelude::*;

use crate::arrays::{indices, matrix};
use crate::batch::{PyBatch, STATE_DIM, read_row, write_row};
use crate::scenario::PyScenario;

/// The vehicles an environment observes.
pub trait Fleet: Sync {
    /// How many.
    fn len(&self) -> usize;
    /// Vehicle `i`'s true state.
    fn state(&self, i: usize) -> State;
    /// Its time since its last reset, s.
    fn time(&self, i: usize) -> f64;
    /// Whether it still flies (not stopped as non-finite or diverged).
    fn flying(&self, i: usize) -> bool;
    /// The task's trajectory it is scored against.
    fn trajectory(&self, i: usize) -> &Trajectory;
    /// Its largest rotor speed, rad/s.
    fn max_rotor_speed(&self, i: usize) -> f64;
}

impl Fleet for PyBatch {
    fn len(&self) -> usize {
        self.batch().len()
    }
    fn state(&self, i: usize) -> State {
        self.batch().state(i)
    }
    fn time(&self, i: usize) -> f64 {
        self.batch().time(i)
    }
    fn flying(&self, i: usize) -> bool {
        self.batch().status(i).is_flying()
    }
    fn trajectory(&self, i: usize) -> &Trajectory {
        PyBatch::trajectory(self, i)
    }
    fn max_rotor_speed(&self, i: usize) -> f64 {
        PyBatch::max_rotor_speed(self, i)
    }
}

/// The physical scales of the normalised setpoint actions
/// (`quatcopter.gym.actions`).
#[derive(Debug, Clone, Copy)]
struct Scales {
    /// Body rate at `|a| = 1`, rad/s.
    max_rate: f64,
    /// Position offset at `|a| = 1`, m.
    max_offset: f64,
    /// Speed per axis at `|a| = 1`, m/s.
    max_speed: f64,
}

/// How an action row enters the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// `Reference::Rates`: thrust `(1 + a0) m g`, rates `max_rate · a[1..4]`.
    Rates,
    /// `Reference::Path`: the task's point plus `max_offset · a[0..3]`,
    /// yaw `ψ_d + π a3`.
    Position,
    /// `Reference::Velocity`: `max_speed · a[0..3]`, yaw `ψ_d + π a3`.
    Velocity,
}

impl Mode {
    fn parse(s: &str) -> PyResult<Self> {
        match s {
            "rates" => Ok(Self::Rates),
            "position" => Ok(Self::Position),
            "velocity" => Ok(Self::Velocity),
            _ => Err(PyValueError::new_err(format!(
                "mode must be rates, position or velocity; got {s:?}"
            ))),
        }
    }

    /// The setpoint for action `a` (each entry in [-1, 1]) against the
    /// task's path point `p`.
    fn reference(self, a: &[f64], p: &PathPoint, k: Scales) -> Reference {
        let v3 = |s: f64| Vector3::new(a[0], a[1], a[2]) * s;
        let yaw = p.yaw + core::f64::consts::PI * a[3];
        match self {
            Self::Rates => Reference::Rates(RatesPoint {
                rates_b: Vector3::new(a[1], a[2], a[3]) * k.max_rate,
                thrust_to_weight: 1.0 + a[0],
            }),
            Self::Position => Reference::Path(PathPoint {
                position: p.position + v3(k.max_offset),
                velocity: p.velocity,
                acceleration: p.acceleration,
                yaw,
            }),
            Self::Velocity => Reference::Velocity(VelocityPoint {
                velocity: v3(k.max_speed),
                acceleration: Vector3::zeros(),
                yaw,
            }),
        }
    }
}

/// One vehicle of a [`PyRunSet`].
#[derive(Clone)]
struct Member {
    run: Run,
    /// What a reset starts from.
    simulation: Simulation,
    /// The task's trajectory (the run itself flies setpoints).
    trajectory: Trajectory,
    max_rotor_speed: f64,
}

impl Member {
    fn new(simulation: Simulation, initial: State) -> Self {
        let trajectory = simulation.trajectory().clone();
        let max_rotor_speed = simulation.vehicle().motor().max_speed();
        let mut run = simulation.start(initial);
        run.set_end(None);
        Self {
            run,
            simulation,
            trajectory,
            max_rotor_speed,
        }
    }
}

/// `N` vehicles, each a run of `Simulation::run`'s loop stepped by the
/// caller (`quatcopter_core::sim::Run`), flying setpoints through the
/// preset cascade: what the environments' ``rates``, ``position`` and
/// ``velocity`` modes fly (the batch engine takes only voltages from
/// outside so far). The whole world of the scenario flies (wind, drag,
/// ground, sensors and the estimator the controller reads). Stepping
/// releases the GIL and shares the vehicles over the cores.
#[pyclass(name = "RunSet", module = "quatcopter")]
pub struct PyRunSet {
    members: Vec<Member>,
    dt: f64,
}

impl Fleet for PyRunSet {
    fn len(&self) -> usize {
        self.members.len()
    }
    fn state(&self, i: usize) -> State {
        *self.members[i].run.state()
    }
    fn time(&self, i: usize) -> f64 {
        self.members[i].run.time()
    }
    fn flying(&self, i: usize) -> bool {
        matches!(self.members[i].run.status(), Status::Completed)
    }
    fn trajectory(&self, i: usize) -> &Trajectory {
        &self.members[i].trajectory
    }
    fn max_rotor_speed(&self, i: usize) -> f64 {
        self.members[i].max_rotor_speed
    }
}

#[pymethods]
impl PyRunSet {
    /// ``n`` copies of ``scenario`` at its initial state, each flying the
    /// scenario as it is (its ``sim.seed`` too: with wind or sensors the
    /// copies share their random streams). Raises ValueError for a scheme
    /// controller (its setpoints are its own blocks').
    #[new]
    #[pyo3(signature = (scenario, n = 1))]
    fn new(scenario: PyRef<'_, PyScenario>, n: usize) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err("a run set needs n >= 1 vehicles"));
        }
        let s = &scenario.scenario;
        if !matches!(
            s.simulation().controller(),
            quatcopter_core::sim::Controller::Preset(_)
        ) {
            return Err(PyValueError::new_err(format!(
                "{}: setpoint actions fly the preset cascade; this scenario's controller is a block-diagram scheme",
                scenario.label
            )));
        }
        let member = Member::new(s.simulation().clone(), s.initial());
        Ok(Self {
            members: vec![member; n],
            dt: s.simulation().clock().dt(),
        })
    }

    fn __len__(&self) -> usize {
        self.members.len()
    }

    /// The step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// ``steps`` physics steps of every vehicle with the setpoint of its
    /// action row ``actions[i]`` (an ``(N, 4)`` float64 array, each entry
    /// in [-1, 1]) held, ``mode`` ``"rates"``, ``"position"`` or
    /// ``"velocity"`` (``quatcopter.gym.actions``).
    #[pyo3(signature = (mode, actions, steps, max_rate, max_offset, max_speed))]
    #[allow(clippy::too_many_arguments)]
    fn step_setpoints(
        &mut self,
        py: Python<'_>,
        mode: &str,
        actions: &Bound<'_, PyAny>,
        steps: u64,
        max_rate: f64,
        max_offset: f64,
        max_speed: f64,
    ) -> PyResult<()> {
        let mode = Mode::parse(mode)?;
        let n = self.members.len();
        let a = matrix(actions, "actions", n, 4)?;
        let a = a.as_array();
        if let Some(((r, c), v)) = a.indexed_iter().find(|(_, v)| v.abs() > 1.0) {
            return Err(PyValueError::new_err(format!(
                "`actions`[{r}, {c}] = {v}: setpoint actions must be in [-1, 1]"
            )));
        }
        let rows: Vec<[f64; 4]> = a
            .rows()
            .into_iter()
            .map(|r| [r[0], r[1], r[2], r[3]])
            .collect();
        let k = Scales {
            max_rate,
            max_offset,
            max_speed,
        };
        let members = &mut self.members;
        py.detach(|| {
            members.par_iter_mut().zip(&rows).for_each(|(m, a)| {
                if m.run.has_ended() {
                    return;
                }
                let t = m.run.time();
                let Reference::Path(p) = m.trajectory.reference(t) else {
                    return;
                };
                m.run
                    .set_trajectory(Trajectory::Setpoint(mode.reference(a, &p, k)));
                for _ in 0..steps {
                    if m.run.step(&mut |_: &Sample<'_>| {}).is_some() {
                        break;
                    }
                }
            });
        });
        Ok(())
    }

    /// Puts vehicle ``ids[k]`` at state row ``states[k]`` (columns
    /// :data:`STATE_COLUMNS`), time 0, its run started afresh.
    fn reset_to(&mut self, ids: &Bound<'_, PyAny>, states: &Bound<'_, PyAny>) -> PyResult<()> {
        let ids = indices(ids, "ids", self.members.len())?;
        let a = matrix(states, "states", ids.len(), STATE_DIM)?;
        let a = a.as_array();
        let rows = (0..ids.len())
            .map(|k| read_row(&a.row(k).to_vec(), "states", k))
            .collect::<PyResult<Vec<_>>>()?;
        for (&i, s) in ids.iter().zip(rows) {
            let sim = self.members[i].simulation.clone();
            self.members[i] = Member::new(sim, s);
        }
        Ok(())
    }

    /// Every vehicle's true state: a new ``(N, 17)`` array.
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.members.len();
        let mut flat = vec![0.0; n * STATE_DIM];
        for (m, row) in self.members.iter().zip(flat.chunks_exact_mut(STATE_DIM)) {
            write_row(m.run.state(), row);
        }
        PyArray1::from_vec(py, flat)
            .reshape([n, STATE_DIM])
            .expect("n * 17 elements")
    }

    /// Each vehicle's time since its last reset, s.
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.members.iter().map(|m| m.run.time()).collect())
    }

    /// The voltages of each vehicle's last control step: ``(N, 4)``.
    fn voltages<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.members.len();
        let v: Vec<f64> = self
            .members
            .iter()
            .flat_map(|m| {
                let u: Vector4<f64> = m.run.control().voltages;
                u.data.0[0]
            })
            .collect();
        PyArray1::from_vec(py, v).reshape([n, 4]).expect("n * 4")
    }

    /// Each vehicle's status name (``ok`` while it flies).
    fn status_names(&self) -> Vec<&'static str> {
        self.members.iter().map(|m| m.run.status().name()).collect()
    }
}
