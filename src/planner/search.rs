//! The query: the heuristic table, the lattice search, and the plan it returns.

use super::*;

impl Planner {
    /// The heuristic table for `goal`, from the cache or built (`None` when `stop` ended the
    /// build), and whether it came from the cache.
    fn heuristic_for(
        &self,
        goal: &Pose2,
        cell_m: f64,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<(Arc<ObstacleHeuristic>, bool)> {
        let key = (
            (goal.x / cell_m).floor() as i64,
            (goal.y / cell_m).floor() as i64,
            cell_m.to_bits(),
        );
        if let Some(h) = self
            .heuristics
            .lock()
            .ok()
            .and_then(|m| m.get(&key).cloned())
        {
            return Some((h, true));
        }
        let bounds = self.world.bounds_m();
        let inscribed = self.robot.footprint.inscribed_radius_m();
        let checker = &self.checker;
        let table = Arc::new(ObstacleHeuristic::build_until(
            bounds,
            cell_m,
            [goal.x, goal.y],
            inscribed,
            |p| {
                (
                    checker.obstacle_distance_lower_bound_m(p),
                    checker.obstacle_distance_upper_bound_m(p),
                )
            },
            stop,
        )?);
        if let Ok(mut m) = self.heuristics.lock() {
            // Bounded: a planner asked for many distinct goals starts its cache afresh rather
            // than growing without limit (a table is a pure function of world and goal, so
            // this changes timings only, never a plan).
            let cached_cells: usize = m.values().map(|t| t.cell_count()).sum();
            if m.len() >= MAX_CACHED_TABLES
                || cached_cells.saturating_add(table.cell_count()) > MAX_CACHED_TABLE_CELLS
            {
                m.clear();
            }
            m.insert(key, table.clone());
        }
        Some((table, false))
    }

    /// Plans from `start` to `goal` within `tolerance` and `budget`: the search alone, with
    /// no velocity profile and no independent check ([`Planner::solve`] runs all three).
    pub fn plan(
        &self,
        start: Pose2,
        goal: Pose2,
        tolerance: GoalTolerance,
        budget: &Budget,
    ) -> Result<Plan, PlanError> {
        if !(tolerance.position_m.is_finite() && tolerance.position_m >= 0.0) {
            return Err(PlanError::InvalidConfig {
                field: "goal_tolerance.position_m",
                value: tolerance.position_m.to_string(),
                reason: "must be a finite number of metres >= 0",
            });
        }
        if !(tolerance.heading_rad.is_finite() && tolerance.heading_rad >= 0.0) {
            return Err(PlanError::InvalidConfig {
                field: "goal_tolerance.heading_rad",
                value: tolerance.heading_rad.to_string(),
                reason: "must be a finite number of radians >= 0",
            });
        }
        // One deadline for the whole query: heuristic table, search and the reverse probe.
        let own_deadline =
            Instant::now() + Duration::from_secs_f64(self.config.time_budget_ms / 1e3);
        let deadline = budget
            .deadline
            .map_or(own_deadline, |d| d.min(own_deadline));
        let start = start.normalized();
        let goal = goal.normalized();
        if let Some(problem) = self.pose_problem(&start) {
            return Err(PlanError::StartInvalid {
                pose: start,
                problem,
            });
        }
        if let Some(problem) = self.pose_problem(&goal) {
            return Err(PlanError::GoalInvalid {
                pose: goal,
                problem,
            });
        }
        let reverse = self.robot.platform.allows_reverse();
        let result = self.search(start, goal, tolerance, budget, deadline, reverse);
        match result {
            Err(PlanError::NoPath { stats, .. }) if !reverse => Err(PlanError::NoPath {
                stats,
                reverse_would_help: self
                    .reverse_would_help(start, goal, tolerance, budget, deadline),
            }),
            Err(PlanError::BudgetExhausted {
                budget: b, stats, ..
            }) if !reverse => Err(PlanError::BudgetExhausted {
                budget: b,
                stats,
                reverse_would_help: self
                    .reverse_would_help(start, goal, tolerance, budget, deadline),
            }),
            other => other,
        }
    }

    /// For a forward-only robot that found no path: whether a search that may reverse finds
    /// one within what is left of the same budget. `None` when that search ran out of budget
    /// (or was cancelled) too: unknown.
    fn reverse_would_help(
        &self,
        start: Pose2,
        goal: Pose2,
        tol: GoalTolerance,
        budget: &Budget,
        deadline: Instant,
    ) -> Option<bool> {
        match self.search(start, goal, tol, budget, deadline, true) {
            Ok(_) => Some(true),
            Err(PlanError::NoPath { .. } | PlanError::GoalUnreachable) => Some(false),
            Err(_) => None,
        }
    }

    fn search(
        &self,
        start: Pose2,
        goal: Pose2,
        tolerance: GoalTolerance,
        budget: &Budget,
        deadline: Instant,
        reverse: bool,
    ) -> Result<Plan, PlanError> {
        let cell_m = self.lattice_cell_m();
        let table_cells = self.heuristic_table_cells();
        if table_cells.is_nan() || table_cells > self.max_table_cells as f64 {
            let b = self.world.bounds_m();
            return Err(PlanError::InvalidConfig {
                field: "lattice_cell_m",
                value: format!(
                    "{} (the heuristic table over the world's {} m x {} m has {} cells and needs about {})",
                    self.heuristic_cell_m(),
                    b[2] - b[0],
                    b[3] - b[1],
                    crate::text::human_count(table_cells),
                    crate::text::human_bytes(table_cells * TABLE_BYTES_PER_CELL as f64)
                ),
                reason: "the table exceeds the planner's max_table_cells limit; use a coarser lattice_cell_m, smaller bounds or Planner::with_max_table_cells",
            });
        }
        let cancelled = AtomicBool::new(false);
        // The CPU-time budget counts the calling thread's CPU time from here (a poll from
        // another thread, in the parallel table build, checks the wall clock only).
        let caller = std::thread::current().id();
        let cpu_limit = self.config.cpu_budget_ms.and_then(|ms| {
            Some(crate::problem::thread_cpu_time()? + Duration::from_secs_f64(ms / 1e3))
        });
        let out_of_cpu = AtomicBool::new(false);
        let stop = || {
            if budget
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                cancelled.store(true, Ordering::Relaxed);
                return true;
            }
            if let Some(limit) = cpu_limit
                && std::thread::current().id() == caller
                && crate::problem::thread_cpu_time().is_some_and(|t| t >= limit)
            {
                out_of_cpu.store(true, Ordering::Relaxed);
                return true;
            }
            Instant::now() >= deadline
        };
        let t0 = Instant::now();
        let heuristic = self.heuristic_for(&goal, self.heuristic_cell_m(), &stop);
        let heuristic_ms = t0.elapsed().as_secs_f64() * 1e3;
        // A stop by `stop`, during the table build or the search: cancelled, or out of time.
        let stopped = |stats: PlanStats| {
            if cancelled.load(Ordering::Relaxed) {
                PlanError::Cancelled { stats }
            } else {
                let which = match self.config.cpu_budget_ms {
                    Some(ms) if out_of_cpu.load(Ordering::Relaxed) => BudgetLimit::CpuBudgetMs(ms),
                    _ => BudgetLimit::TimeBudgetMs(self.config.time_budget_ms),
                };
                PlanError::BudgetExhausted {
                    budget: which,
                    stats,
                    reverse_would_help: None,
                }
            }
        };
        let Some((h2d, cached)) = heuristic else {
            return Err(stopped(PlanStats {
                heuristic_ms,
                ..PlanStats::default()
            }));
        };
        if !h2d.is_reachable([start.x, start.y]) {
            return Err(PlanError::GoalUnreachable);
        }
        let spec = match &self.robot.platform {
            Platform::Car(c) => LatticeSpec::car(
                start,
                cell_m,
                self.config.heading_bins,
                c.min_turn_radius_m(),
                reverse,
            ),
            Platform::DiffDrive(_) => LatticeSpec::diff_drive(start, cell_m, reverse),
        };
        let validator = WorldValidator {
            checker: &self.checker,
            round: matches!(self.robot.footprint, crate::robot::Footprint::Circle { .. }),
            extra: self.validator.as_deref(),
        };
        let t1 = Instant::now();
        let roles = LatticeRoles {
            validator: &validator,
            heuristic2d: &h2d,
            stop: &stop,
        };
        let mut problem = LatticeProblem::new(&spec, self.cost_model(), roles, goal, tolerance);
        problem.max_gear_changes = self.config.max_gear_changes;
        problem.analytic = self.config.analytic_expansion;
        problem.heuristic_weight = self.config.heuristic_weight;
        problem.custom_heuristic = self
            .heuristic
            .as_ref()
            .map(|(h, mode)| (h.as_ref() as &dyn Heuristic, *mode));
        let start_state = problem.start_state();
        let options = SearchOptions {
            max_expansions: self.config.max_expansions,
            accept_first_finish: self.config.accept_first_solution,
            poll_every: POLL_EVERY_EXPANSIONS,
            keep_tree: false,
        };
        let outcome = astar(&mut problem, start_state, &options);
        let search_ms = t1.elapsed().as_secs_f64() * 1e3;
        let stats = PlanStats {
            expansions: outcome.stats.expansions,
            generated: outcome.stats.generated,
            motion_checks: problem.motion_checks,
            analytic_shots: problem.shots_tried,
            heuristic_cells: h2d.cell_count(),
            heuristic_cached: cached,
            heuristic_ms,
            search_ms,
        };
        match outcome.status {
            SearchStatus::Found => {}
            SearchStatus::Exhausted => {
                return Err(PlanError::NoPath {
                    stats,
                    reverse_would_help: None,
                });
            }
            SearchStatus::ExpansionBudget => {
                return Err(PlanError::BudgetExhausted {
                    budget: BudgetLimit::MaxExpansions(self.config.max_expansions),
                    stats,
                    reverse_would_help: None,
                });
            }
            SearchStatus::Stopped => return Err(stopped(stats)),
        }
        let mut motions: Vec<(Pose2, Primitive)> = Vec::new();
        for (_, edge) in &outcome.path {
            if let Some(edge) = edge {
                motions.extend(edge.iter().copied());
            }
        }
        let end = match &outcome.finish {
            Some(edge) => {
                motions.extend(edge.iter().copied());
                goal
            }
            None => outcome.path.last().map_or(start, |(s, _)| s.pose),
        };
        let step_m = self.sample_step_m();
        let r_max = self.robot.footprint.max_radius_m().max(1e-3);
        let step_rad = (step_m / r_max).min(0.1);
        let samples = if motions.is_empty() {
            vec![]
        } else {
            crate::motion::sample_chain(&motions, end, step_m, step_rad)
        };
        let path = if samples.len() >= 2 {
            Path::from_samples(samples).map_err(|e| PlanError::Internal(e.to_string()))?
        } else {
            // The start already satisfies the goal tolerance: nothing to drive.
            Path::at_rest(start)
        };
        Ok(Plan {
            start,
            goal,
            motions,
            path,
            cost: outcome.cost,
            stats,
            lattice_cell_m: cell_m,
        })
    }
}
