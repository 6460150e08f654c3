//! What the environments fly: the batch engine (the vector env, and the
//! single env's voltages) or caller-stepped runs
//! (`quatcopter_core::sim::Run`: the single env's setpoint modes, the
//! reference the batch is held to), and what both show the observation
//! ([`Fleet`]).

use nalgebra::Vector4;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quatcopter_core::batch::VehicleSpec;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::{Run, Sample, Simulation};
use quatcopter_core::trajectory::{Reference, Trajectory};
use rayon::prelude::*;

use crate::arrays::indices;
use crate::batch::{PyBatch, read_rows, state_array};
use crate::scenario::PyScenario;
use crate::setpoint::{Scales, Setpoints};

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
        self.batch().status(i).is_ok()
    }
    fn trajectory(&self, i: usize) -> &Trajectory {
        PyBatch::trajectory(self, i)
    }
    fn max_rotor_speed(&self, i: usize) -> f64 {
        PyBatch::max_rotor_speed(self, i)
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
/// preset cascade: what the single environment's ``rates``, ``position``
/// and ``velocity`` modes fly (the vector environment flies the batch
/// engine, and is tested equal to it). The whole world of the scenario
/// flies (wind, drag, ground, sensors and the estimator the controller
/// reads). Stepping releases the GIL and shares the vehicles over the
/// cores.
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
        self.members[i].run.status().is_ok()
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
        let n = self.members.len();
        let scales = Scales {
            max_rate,
            max_offset,
            max_speed,
        };
        let sp = Setpoints::read(mode, actions, n, scales)?;
        let references = self
            .members
            .iter()
            .enumerate()
            .map(|(i, m)| sp.reference(i, &m.trajectory, m.run.time()))
            .collect::<PyResult<Vec<Reference>>>()?;
        let members = &mut self.members;
        py.detach(|| {
            members.par_iter_mut().zip(references).for_each(|(m, r)| {
                if m.run.has_ended() {
                    return;
                }
                m.run.set_trajectory(Trajectory::Setpoint(r));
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
        let rows = read_rows(states, "states", ids.len())?;
        for (&i, s) in ids.iter().zip(rows) {
            let sim = self.members[i].simulation.clone();
            self.members[i] = Member::new(sim, s);
        }
        Ok(())
    }

    /// Starts vehicle ``ids[k]`` afresh at state row ``states[k]``, time 0,
    /// flying ``scenarios[k]`` (its vehicle, world, controller, sensors;
    /// when None, what it flew so far) with every random stream of its
    /// run (turbulence, sensor noise) drawn from ``seeds[k]``: the run
    /// ``Batch.reset_with`` gives the batch's vehicle, bit for bit.
    /// Raises ValueError for lists of other lengths, a scenario of another
    /// ``sim.dt`` or with a scheme controller; nothing is reset then.
    #[pyo3(signature = (ids, states, seeds, scenarios = None))]
    fn reset_with(
        &mut self,
        ids: &Bound<'_, PyAny>,
        states: &Bound<'_, PyAny>,
        seeds: Vec<u64>,
        scenarios: Option<Vec<PyRef<'_, PyScenario>>>,
    ) -> PyResult<()> {
        let ids = indices(ids, "ids", self.members.len())?;
        let rows = read_rows(states, "states", ids.len())?;
        crate::batch::check_lengths(ids.len(), seeds.len(), scenarios.as_ref().map(Vec::len))?;
        let mut fresh = Vec::with_capacity(ids.len());
        for (k, (&i, s)) in ids.iter().zip(&rows).enumerate() {
            let (sim, label) = match &scenarios {
                Some(list) => (list[k].scenario.simulation(), list[k].label.as_str()),
                None => (&self.members[i].simulation, "the run set's scenario"),
            };
            let dt = sim.clock().dt();
            if dt.to_bits() != self.dt.to_bits() {
                return Err(PyValueError::new_err(format!(
                    "scenarios[{k}] ({label}) has sim.dt = {dt}, the run set {}: one step for all",
                    self.dt
                )));
            }
            let spec = VehicleSpec::from_simulation(sim, *s, seeds[k])
                .map_err(|e| PyValueError::new_err(format!("{label}: {e}")))?;
            let seeded = spec
                .simulation(sim.clock())
                .map_err(|e| PyValueError::new_err(format!("{label}: {e}")))?;
            fresh.push((i, Member::new(seeded, *s)));
        }
        for (i, m) in fresh {
            self.members[i] = m;
        }
        Ok(())
    }

    /// Every vehicle's true state: a new ``(N, 17)`` array.
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        state_array(py, self.members.iter().map(|m| *m.run.state()))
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
