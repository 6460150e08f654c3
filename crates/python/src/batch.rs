//! `quatcopter.Batch`: the batch engine with numpy in and out.

use nalgebra::Vector4;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quatcopter_core::batch::{Batch, VehicleSpec};
use quatcopter_core::dynamics::{STATE_ROW, State};
use quatcopter_core::sim::Status;
use quatcopter_core::trajectory::{PathPoint, Reference, Trajectory};

use crate::arrays::{indices, matrix};
use crate::scenario::PyScenario;
use crate::setpoint::{Scales, Setpoints};

/// The columns of a state row (the core's [`State::COLUMNS`], log.csv's
/// names).
pub const STATE_COLUMNS: [&str; STATE_ROW] = State::COLUMNS;

/// Number of [`STATE_COLUMNS`].
pub const STATE_DIM: usize = STATE_ROW;

/// A row of [`STATE_COLUMNS`] as a state ([`State::from_row`]: finite, the
/// quaternion normalised).
///
/// # Errors
/// `ValueError` naming `name`[`index`] and the column.
pub fn read_row(row: &[f64; STATE_ROW], name: &str, index: usize) -> PyResult<State> {
    State::from_row(row).map_err(|e| PyValueError::new_err(format!("`{name}`[{index}]: {e}")))
}

/// The rows of `states` (a `(rows, 17)` float64 array of
/// [`STATE_COLUMNS`]) as states.
///
/// # Errors
/// As [`matrix`] and [`read_row`], naming `name`.
pub fn read_rows(states: &Bound<'_, PyAny>, name: &str, rows: usize) -> PyResult<Vec<State>> {
    let a = matrix(states, name, rows, STATE_DIM)?;
    let a = a.as_array();
    (0..rows)
        .map(|k| {
            let mut row = [0.0; STATE_ROW];
            row.iter_mut().zip(a.row(k)).for_each(|(r, x)| *r = *x);
            read_row(&row, name, k)
        })
        .collect()
}

/// `states` as one new `(N, 17)` float64 array, a row of
/// [`STATE_COLUMNS`] each.
pub fn state_array<'py>(
    py: Python<'py>,
    states: impl ExactSizeIterator<Item = State>,
) -> Bound<'py, PyArray2<f64>> {
    let n = states.len();
    let flat: Vec<f64> = states.flat_map(|s| s.to_row()).collect();
    PyArray1::from_vec(py, flat)
        .reshape([n, STATE_DIM])
        .expect("n * 17 elements")
}

/// That `seeds` (and `scenarios`, when given) have one entry per id.
///
/// # Errors
/// `ValueError` naming the list of another length.
pub fn check_lengths(ids: usize, seeds: usize, scenarios: Option<usize>) -> PyResult<()> {
    if seeds != ids {
        return Err(PyValueError::new_err(format!(
            "`seeds` has {seeds} entries for {ids} ids: one seed per id"
        )));
    }
    if let Some(s) = scenarios
        && s != ids
    {
        return Err(PyValueError::new_err(format!(
            "`scenarios` has {s} entries for {ids} ids: one scenario per id"
        )));
    }
    Ok(())
}

/// Steps per GIL-free slice of a long `run` (signals are checked between).
const SLICE_STEPS: u64 = 1000;

/// `N` vehicles flown together by the batch engine (`quatcopter_core::batch`):
/// the paper's plant and preset cascade in SIMD lanes over every core.
///
/// States are one ``(N, 17)`` float64 array, columns :data:`STATE_COLUMNS`.
/// Stepping releases the GIL. No Python object is made per vehicle per
/// step.
#[pyclass(name = "Batch", module = "quatcopter")]
pub struct PyBatch {
    inner: Batch,
    /// The scenarios' labels, for messages.
    label: String,
}

impl PyBatch {
    fn from_specs(specs: &[VehicleSpec], dt: f64, label: String) -> PyResult<Self> {
        let inner =
            Batch::new(dt, specs).map_err(|e| PyValueError::new_err(format!("{label}: {e}")))?;
        Ok(Self { inner, label })
    }

    fn spec(s: &PyScenario, initial: State, seed: u64) -> PyResult<VehicleSpec> {
        VehicleSpec::from_simulation(s.scenario.simulation(), initial, seed).map_err(|e| {
            PyValueError::new_err(format!(
                "{}: {e} (the batch engine flies the preset cascade)",
                s.label
            ))
        })
    }

    /// The batch itself, for the other front-end modules.
    pub fn batch_mut(&mut self) -> &mut Batch {
        &mut self.inner
    }

    /// The batch itself.
    pub fn batch(&self) -> &Batch {
        &self.inner
    }

    /// Vehicle `i`'s trajectory.
    pub fn trajectory(&self, i: usize) -> &Trajectory {
        &self.inner.spec(i).trajectory
    }

    /// Vehicle `i`'s largest rotor speed, rad/s.
    pub fn max_rotor_speed(&self, i: usize) -> f64 {
        self.inner.spec(i).vehicle.motor().max_speed()
    }
}

#[pymethods]
impl PyBatch {
    /// ``n`` copies of ``scenario``'s vehicle, all starting at the
    /// scenario's initial state (or at the rows of ``states``), vehicle
    /// ``i`` with seed ``scenario.seed() + i``.
    ///
    /// The batch flies the scenario's whole world (wind, gusts, Dryden
    /// turbulence, drag, ground, disturbances, sensors and the EKF,
    /// missions, a control rate below the step rate), bit for bit as
    /// :func:`run` flies each vehicle. Raises ValueError for a scenario
    /// whose controller is a block-diagram scheme (schemes fly one vehicle
    /// at a time: :func:`run`).
    #[new]
    #[pyo3(signature = (scenario, n = 1, *, states = None))]
    fn new(
        scenario: PyRef<'_, PyScenario>,
        n: usize,
        states: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err("a batch needs n >= 1 vehicles"));
        }
        let s = &*scenario;
        let initial: Vec<State> = match states {
            None => vec![s.scenario.initial(); n],
            Some(obj) => read_rows(obj, "states", n)?,
        };
        let specs = initial
            .into_iter()
            .enumerate()
            .map(|(i, st)| Self::spec(s, st, s.scenario.seed().wrapping_add(i as u64)))
            .collect::<PyResult<Vec<_>>>()?;
        Self::from_specs(
            &specs,
            s.scenario.simulation().clock().dt(),
            s.label.clone(),
        )
    }

    /// One vehicle per scenario, each with its own parameters (domain
    /// randomisation), initial state and seed ``sim.seed``. Every scenario
    /// must have the same ``sim.dt``.
    #[staticmethod]
    fn from_scenarios(scenarios: Vec<PyRef<'_, PyScenario>>) -> PyResult<Self> {
        let Some(first) = scenarios.first() else {
            return Err(PyValueError::new_err(
                "from_scenarios needs at least one scenario",
            ));
        };
        let dt = first.scenario.simulation().clock().dt();
        let mut specs = Vec::with_capacity(scenarios.len());
        for (i, s) in scenarios.iter().enumerate() {
            let d = s.scenario.simulation().clock().dt();
            if d.to_bits() != dt.to_bits() {
                return Err(PyValueError::new_err(format!(
                    "scenarios[{i}] ({}) has sim.dt = {d}, scenarios[0] ({}) {dt}: a batch has one step",
                    s.label, first.label
                )));
            }
            specs.push(Self::spec(s, s.scenario.initial(), s.scenario.seed())?);
        }
        Self::from_specs(&specs, dt, first.label.clone())
    }

    /// Number of vehicles.
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// Columns of a state row (17).
    #[getter]
    fn state_dim(&self) -> usize {
        STATE_DIM
    }

    /// The kernel build the CPU runs: ``"avx512f"``, ``"avx2"`` or
    /// ``"baseline"`` (all compute the same bits).
    #[staticmethod]
    fn kernel() -> &'static str {
        Batch::kernel().name()
    }

    /// Threads the batch shares its vehicles over.
    #[staticmethod]
    fn threads() -> usize {
        Batch::threads()
    }

    /// One step of every flying vehicle (the cascade flies the scenario's
    /// trajectory).
    fn step(&mut self, py: Python<'_>) {
        let b = &mut self.inner;
        py.detach(|| b.step());
    }

    /// ``steps`` steps of every flying vehicle; the same bits as ``steps``
    /// calls of :meth:`step`. Ctrl-C is honoured between slices of 1000
    /// steps.
    fn run(&mut self, py: Python<'_>, steps: u64) -> PyResult<()> {
        let mut left = steps;
        while left > 0 {
            let k = left.min(SLICE_STEPS);
            let b = &mut self.inner;
            py.detach(|| b.run(k));
            left -= k;
            py.check_signals()?;
        }
        Ok(())
    }

    /// ``steps`` steps of every flying vehicle with the motor voltages
    /// ``u[i] = (U1, U2, U3, U4)`` (normalised, each in [0, 1], eq. 6)
    /// held, in place of the cascade. ``u`` is an ``(N, 4)`` float64 array.
    #[pyo3(signature = (u, steps = 1))]
    fn step_with_voltages(
        &mut self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        steps: u64,
    ) -> PyResult<()> {
        let n = self.inner.len();
        let a = matrix(u, "u", n, 4)?;
        let a = a.as_array();
        let mut volts = Vec::with_capacity(n);
        for (i, r) in a.rows().into_iter().enumerate() {
            if let Some(c) = (0..4).find(|&c| !(0.0..=1.0).contains(&r[c])) {
                return Err(PyValueError::new_err(format!(
                    "`u`[{i}, {c}] = {}: normalised voltages must be in [0, 1]",
                    r[c]
                )));
            }
            volts.push(Vector4::new(r[0], r[1], r[2], r[3]));
        }
        let b = &mut self.inner;
        py.detach(|| {
            for _ in 0..steps {
                b.step_with_voltages(&volts)?;
            }
            Ok::<(), quatcopter_core::batch::BatchError>(())
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Puts vehicles ``ids`` (all when None) back at their initial state,
    /// time 0, flying, their statistics cleared.
    #[pyo3(signature = (ids = None))]
    fn reset(&mut self, ids: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let ids = match ids {
            None => (0..self.inner.len()).collect(),
            Some(ids) => indices(ids, "ids", self.inner.len())?,
        };
        self.inner.reset(&ids);
        Ok(())
    }

    /// Puts vehicle ``ids[k]`` at state row ``states[k]`` (a
    /// ``(len(ids), 17)`` float64 array, columns :data:`STATE_COLUMNS`; the
    /// quaternion is normalised), time 0, flying, its statistics cleared.
    fn reset_to(&mut self, ids: &Bound<'_, PyAny>, states: &Bound<'_, PyAny>) -> PyResult<()> {
        let ids = indices(ids, "ids", self.inner.len())?;
        let rows = read_rows(states, "states", ids.len())?;
        for (&i, s) in ids.iter().zip(&rows) {
            self.inner.reset_to(i, s);
        }
        Ok(())
    }

    /// Starts vehicle ``ids[k]`` afresh at state row ``states[k]``, time 0,
    /// flying, its statistics cleared, with ``scenarios[k]``'s vehicle,
    /// world, controller, trajectory and sensors (when None, what it flew
    /// so far) and every random stream (turbulence, sensor noise) drawn
    /// from ``seeds[k]`` (``Batch::reset_with``: from then on it flies as
    /// a fresh batch of that scenario, seed and start, bit for bit). What
    /// the environments do at each episode's start (domain randomisation,
    /// each episode's own streams).
    ///
    /// Raises ValueError for lists of other lengths, a scenario of another
    /// ``sim.dt``, with a scheme controller, or that adds or removes
    /// sensors; nothing is reset then.
    #[pyo3(signature = (ids, states, seeds, scenarios = None))]
    fn reset_with(
        &mut self,
        ids: &Bound<'_, PyAny>,
        states: &Bound<'_, PyAny>,
        seeds: Vec<u64>,
        scenarios: Option<Vec<PyRef<'_, PyScenario>>>,
    ) -> PyResult<()> {
        let ids = indices(ids, "ids", self.inner.len())?;
        let rows = read_rows(states, "states", ids.len())?;
        check_lengths(ids.len(), seeds.len(), scenarios.as_ref().map(Vec::len))?;
        let dt = self.inner.dt();
        let mut specs = Vec::with_capacity(ids.len());
        for (k, (&i, s)) in ids.iter().zip(&rows).enumerate() {
            let spec = match &scenarios {
                Some(list) => {
                    let sc = &list[k];
                    let d = sc.scenario.simulation().clock().dt();
                    if d.to_bits() != dt.to_bits() {
                        return Err(PyValueError::new_err(format!(
                            "scenarios[{k}] ({}) has sim.dt = {d}, the batch {dt}: a batch has one step",
                            sc.label
                        )));
                    }
                    Self::spec(sc, *s, seeds[k])?
                }
                None => {
                    let mut spec = self.inner.spec(i).clone();
                    spec.initial = *s;
                    spec.seed = seeds[k];
                    spec
                }
            };
            if spec.sensing.is_some() != self.inner.spec(i).sensing.is_some() {
                return Err(PyValueError::new_err(format!(
                    "scenarios[{k}]: vehicle {i} flies {} sensors, this scenario {}: a reset keeps a vehicle on sensors or on the true state",
                    if self.inner.spec(i).sensing.is_some() {
                        "on"
                    } else {
                        "without"
                    },
                    if spec.sensing.is_some() {
                        "has them"
                    } else {
                        "has none"
                    },
                )));
            }
            specs.push((i, spec));
        }
        for (i, spec) in specs {
            self.inner
                .reset_with(i, spec)
                .map_err(|e| PyValueError::new_err(format!("{}: {e}", self.label)))?;
        }
        Ok(())
    }

    /// ``steps`` physics steps of every flying vehicle with the setpoint of
    /// its action row ``actions[i]`` (an ``(N, 4)`` float64 array, each
    /// entry in [-1, 1]) held, through the preset cascade, ``mode``
    /// ``"rates"``, ``"position"`` or ``"velocity"``
    /// (``quatcopter.gym.actions``; the setpoint taken about the
    /// vehicle's trajectory's path point at its time). In one GIL-free
    /// call.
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
        let n = self.inner.len();
        let scales = Scales {
            max_rate,
            max_offset,
            max_speed,
        };
        let sp = Setpoints::read(mode, actions, n, scales)?;
        let references = (0..n)
            .map(|i| sp.reference(i, self.trajectory(i), self.inner.time(i)))
            .collect::<PyResult<Vec<Reference>>>()?;
        let b = &mut self.inner;
        py.detach(|| {
            for _ in 0..steps {
                b.step_with_references(&references)?;
            }
            Ok::<(), quatcopter_core::batch::BatchError>(())
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Every vehicle's state: a new ``(N, 17)`` float64 array, columns
    /// :data:`STATE_COLUMNS`.
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        state_array(py, (0..self.inner.len()).map(|i| self.inner.state(i)))
    }

    /// Each vehicle's reference at its current time: a new ``(N, 10)``
    /// float64 array, columns :data:`REFERENCE_COLUMNS` (``x_d, y_d, z_d``
    /// m, ``vx_d, vy_d, vz_d`` m/s, ``ax_d, ay_d, az_d`` m/s² (the path's
    /// feedforward acceleration; log.csv's columns of those names hold the
    /// cascade's commanded acceleration), ``yaw_d`` rad).
    ///
    /// Raises ValueError when a vehicle's trajectory gives no path point
    /// at its time (an attitude schedule, such as the loop's turn).
    fn references<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.inner.len();
        let mut flat = vec![0.0; n * PathPoint::COLUMNS.len()];
        for (i, row) in flat.chunks_exact_mut(PathPoint::COLUMNS.len()).enumerate() {
            let t = self.inner.time(i);
            let Reference::Path(p) = self.trajectory(i).reference(t) else {
                return Err(PyValueError::new_err(format!(
                    "vehicle {i}: its trajectory gives no path point at t = {t} s (an attitude schedule)"
                )));
            };
            row.copy_from_slice(&p.to_row());
        }
        Ok(PyArray1::from_vec(py, flat)
            .reshape([n, PathPoint::COLUMNS.len()])
            .expect("n * 10 elements"))
    }

    /// The columns of :meth:`references`.
    #[classattr]
    #[allow(non_snake_case)]
    fn REFERENCE_COLUMNS() -> Vec<&'static str> {
        PathPoint::COLUMNS.to_vec()
    }

    /// Every vehicle's time since its last reset, s: a new ``(N,)`` array.
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = (0..self.inner.len()).map(|i| self.inner.time(i)).collect();
        PyArray1::from_vec(py, v)
    }

    /// The voltages ``U1..U4`` applied over each vehicle's last step: a new
    /// ``(N, 4)`` array.
    fn voltages<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.inner.len();
        let v: Vec<f64> = (0..n)
            .flat_map(|i| self.inner.voltages(i).data.0[0])
            .collect();
        PyArray1::from_vec(py, v)
            .reshape([n, 4])
            .expect("n * 4 elements")
    }

    /// Every vehicle's status as a code: a new ``(N,)`` uint8 array,
    /// indices into :attr:`STATUS_NAMES` (0 ``ok``, 1 ``nonfinite``, 2
    /// ``diverged``, 3 ``crashed``: hit the ground too fast or too tilted,
    /// 4 ``collided``, 5 ``battery_empty``).
    fn statuses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        let v: Vec<u8> = self.inner.statuses().map(|s| s.code()).collect();
        PyArray1::from_vec(py, v)
    }

    /// The names of the status codes.
    #[classattr]
    #[allow(non_snake_case)]
    fn STATUS_NAMES() -> Vec<&'static str> {
        Status::NAMES.to_vec()
    }

    /// The columns of a state row.
    #[classattr]
    #[allow(non_snake_case)]
    fn STATE_COLUMNS() -> Vec<&'static str> {
        STATE_COLUMNS.to_vec()
    }

    /// Vehicle ``i``'s run statistics so far, as ``Simulation::run``
    /// reports them (summary.json's ``summary`` keys; what the batch does
    /// not track is left at its default): a dict.
    fn summary<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.inner.len();
        if i >= n {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "vehicle {i} is out of range for a batch of {n} (valid: 0 to {})",
                n - 1
            )));
        }
        let o = self.inner.outcome(i);
        let s = &o.summary;
        let d = PyDict::new(py);
        d.set_item("status", o.status.name())?;
        d.set_item("steps", s.steps)?;
        d.set_item("simulated_time", s.simulated_time)?;
        d.set_item("rms_position_error", s.rms_position_error)?;
        d.set_item("max_position_error", s.max_position_error)?;
        d.set_item("final_position_error", s.final_position_error)?;
        d.set_item("max_tilt", s.max_tilt)?;
        d.set_item("final_tilt", s.final_tilt)?;
        d.set_item("min_altitude", s.min_altitude)?;
        d.set_item("final_speed", s.final_speed)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "<quatcopter.Batch of {} vehicles of {}, dt = {} s>",
            self.inner.len(),
            self.label,
            self.inner.dt()
        )
    }
}
