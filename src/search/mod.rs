//! Generic, deterministic A* over an implicit graph, with budgets, cancellation, a final
//! "analytic" edge to the goal and statistics. It knows nothing about robots.
//!
//! Entry points: [`astar`], [`SearchProblem`], [`SearchOptions`], [`SearchOutcome`].
//!
//! The graph is implicit (Hart, Nilsson & Raphael 1968; the closure-driven style of the
//! `pathfinding` crate): the caller's [`SearchProblem`] lists the successors of a state with
//! edge costs and an edge payload (for the lattice, the motion primitive). A problem may also
//! offer a *finishing edge* from any expanded state straight to the goal (Dolgov et al. 2008
//! call it analytic expansion); such a candidate enters the open list as a goal node with its
//! total cost, so it is returned only when no open node could beat it (or at once when
//! [`SearchOptions::accept_first_finish`] is set).
//!
//! Determinism: costs compare with `total_cmp`; ties in `f` go to the larger `g` (the deeper
//! node), then to the earlier insertion. States are looked up in a hash map (Fx hashing: fast,
//! and the map is never iterated, so results do not depend on hashing).

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::hash::Hash;

use rustc_hash::FxHashMap;
use serde::Serialize;

/// The caller's side of a search.
pub trait SearchProblem {
    /// A search state. `Eq` and `Hash` define which states are the same node (for a lattice:
    /// cell and heading bin); a state may carry more data (a continuous pose), and a cheaper
    /// arrival at the same node replaces the stored state.
    type State: Clone + Eq + Hash;
    /// What an edge carries (for a lattice: the motion primitive and its end pose).
    type Edge: Clone;

    /// Appends the successors of `state` to `out` as `(state, edge cost, edge)`. Costs must
    /// be finite and non-negative.
    fn successors(&mut self, state: &Self::State, out: &mut Vec<(Self::State, f64, Self::Edge)>);

    /// A lower bound on the remaining cost from `state` to the goal (zero is valid).
    fn heuristic(&mut self, state: &Self::State) -> f64;

    /// True when `state` itself satisfies the goal.
    fn is_goal(&mut self, state: &Self::State) -> bool;

    /// An edge from `state` (reached with cost `g`) straight to the goal, with its cost, if one
    /// exists and is valid. Called once per expansion; the default offers none.
    fn finish(&mut self, state: &Self::State, g: f64) -> Option<(f64, Self::Edge)> {
        let _ = (state, g);
        None
    }

    /// Polled every [`SearchOptions::poll_every`] expansions: return true to stop (wall-time
    /// budget, cancellation). The default never stops.
    fn should_stop(&mut self) -> bool {
        false
    }
}

/// Budgets and behaviour of [`astar`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchOptions {
    /// Stop after this many expansions. Default 1,000,000.
    pub max_expansions: usize,
    /// Return the first finishing edge found instead of the cheapest. Default false.
    pub accept_first_finish: bool,
    /// How often [`SearchProblem::should_stop`] is polled, in expansions. Default 64.
    pub poll_every: usize,
    /// Return the search tree in [`SearchOutcome::tree`] (a copy of every node reached).
    /// Default false: the tree stays empty.
    pub keep_tree: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            max_expansions: 1_000_000,
            accept_first_finish: false,
            poll_every: 64,
            keep_tree: false,
        }
    }
}

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SearchStatus {
    /// A path to the goal was found.
    Found,
    /// Every reachable state was expanded: the goal is unreachable on this graph.
    Exhausted,
    /// The expansion budget ran out.
    ExpansionBudget,
    /// [`SearchProblem::should_stop`] asked to stop.
    Stopped,
}

/// Counters of a search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct SearchStats {
    /// States taken off the open list and expanded.
    pub expansions: usize,
    /// Successor edges offered by the problem.
    pub generated: usize,
    /// Nodes whose cost improved after they were first reached.
    pub improved: usize,
    /// Finishing edges offered (successful analytic expansions).
    pub finishes: usize,
}

/// The result of [`astar`].
#[derive(Debug, Clone)]
pub struct SearchOutcome<S, E> {
    /// How the search ended.
    pub status: SearchStatus,
    /// The start state, then each edge taken with the state it leads to. For a path closed by a
    /// finishing edge, the last entry's state is the state the finish left from and its edge is
    /// in [`SearchOutcome::finish`].
    pub path: Vec<(S, Option<E>)>,
    /// The finishing edge that closes the path, if the path ends with one.
    pub finish: Option<E>,
    /// Total cost of the path (including the finishing edge).
    pub cost: f64,
    /// Counters.
    pub stats: SearchStats,
    /// Parent links of every node reached: `(state, parent index, g)`; index 0.. in order of
    /// first reach. For exporting the search tree ([`tree_to_graph`]); empty unless
    /// [`SearchOptions::keep_tree`] asks for it.
    pub tree: Vec<(S, Option<usize>, f64)>,
}

struct Node<S, E> {
    state: S,
    g: f64,
    parent: Option<u32>,
    edge: Option<E>,
    closed: bool,
}

#[derive(Clone, Copy)]
struct OpenEntry {
    f: f64,
    g: f64,
    seq: u64,
    node: u32,
    /// `Some(k)`: a goal candidate through finishing edge `k`.
    finish: Option<u32>,
}

impl PartialEq for OpenEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for OpenEntry {}
impl PartialOrd for OpenEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OpenEntry {
    /// Max-heap order: the smallest f is the greatest; then the largest g; then the smallest seq.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&other.g))
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

/// A* from `start` (cost 0) on `problem`'s implicit graph.
pub fn astar<P: SearchProblem>(
    problem: &mut P,
    start: P::State,
    options: &SearchOptions,
) -> SearchOutcome<P::State, P::Edge> {
    let mut nodes: Vec<Node<P::State, P::Edge>> = Vec::new();
    let mut index: FxHashMap<P::State, u32> = FxHashMap::default();
    let mut finishes: Vec<(u32, P::Edge)> = Vec::new();
    let mut open = BinaryHeap::new();
    let mut stats = SearchStats::default();
    let mut seq = 0u64;
    let mut successors = Vec::new();

    let h0 = problem.heuristic(&start);
    index.insert(start.clone(), 0);
    nodes.push(Node {
        state: start,
        g: 0.0,
        parent: None,
        edge: None,
        closed: false,
    });
    open.push(OpenEntry {
        f: h0,
        g: 0.0,
        seq,
        node: 0,
        finish: None,
    });

    let status = loop {
        let Some(entry) = open.pop() else {
            break SearchStatus::Exhausted;
        };
        if let Some(k) = entry.finish {
            let (node, edge) = finishes[k as usize].clone();
            return outcome(
                SearchStatus::Found,
                &nodes,
                node,
                Some(edge),
                entry.g,
                stats,
                options.keep_tree,
            );
        }
        let id = entry.node as usize;
        if nodes[id].closed || entry.g > nodes[id].g {
            continue; // stale entry
        }
        if problem.is_goal(&nodes[id].state) {
            let g = nodes[id].g;
            return outcome(
                SearchStatus::Found,
                &nodes,
                entry.node,
                None,
                g,
                stats,
                options.keep_tree,
            );
        }
        if stats.expansions >= options.max_expansions {
            break SearchStatus::ExpansionBudget;
        }
        if options.poll_every > 0
            && stats.expansions % options.poll_every == 0
            && problem.should_stop()
        {
            break SearchStatus::Stopped;
        }
        nodes[id].closed = true;
        stats.expansions += 1;
        let g = nodes[id].g;
        let state = nodes[id].state.clone();

        if let Some((cost, edge)) = problem.finish(&state, g) {
            stats.finishes += 1;
            let total = g + cost;
            if options.accept_first_finish {
                return outcome(
                    SearchStatus::Found,
                    &nodes,
                    entry.node,
                    Some(edge),
                    total,
                    stats,
                    options.keep_tree,
                );
            }
            finishes.push((entry.node, edge));
            seq += 1;
            open.push(OpenEntry {
                f: total,
                g: total,
                seq,
                node: entry.node,
                finish: Some((finishes.len() - 1) as u32),
            });
        }

        successors.clear();
        problem.successors(&state, &mut successors);
        for (next, cost, edge) in successors.drain(..) {
            stats.generated += 1;
            if !(cost.is_finite() && cost >= 0.0) {
                continue;
            }
            let g_next = g + cost;
            let next_id = match index.get(&next) {
                Some(&n) => {
                    let node = &mut nodes[n as usize];
                    if node.closed || g_next >= node.g {
                        continue;
                    }
                    // Hybrid A*: the state may carry continuous data beside its key (a
                    // pose); the cheaper arrival replaces it.
                    node.state = next;
                    node.g = g_next;
                    node.parent = Some(entry.node);
                    node.edge = Some(edge);
                    stats.improved += 1;
                    n
                }
                None => {
                    let n = nodes.len() as u32;
                    index.insert(next.clone(), n);
                    nodes.push(Node {
                        state: next,
                        g: g_next,
                        parent: Some(entry.node),
                        edge: Some(edge),
                        closed: false,
                    });
                    n
                }
            };
            let h = problem.heuristic(&nodes[next_id as usize].state);
            seq += 1;
            open.push(OpenEntry {
                f: g_next + h,
                g: g_next,
                seq,
                node: next_id,
                finish: None,
            });
        }
    };
    SearchOutcome {
        status,
        path: Vec::new(),
        finish: None,
        cost: f64::INFINITY,
        stats,
        tree: tree_of(&nodes, options.keep_tree),
    }
}

fn tree_of<S: Clone, E>(nodes: &[Node<S, E>], keep: bool) -> Vec<(S, Option<usize>, f64)> {
    if !keep {
        return Vec::new();
    }
    nodes
        .iter()
        .map(|n| (n.state.clone(), n.parent.map(|p| p as usize), n.g))
        .collect()
}

fn outcome<S: Clone, E: Clone>(
    status: SearchStatus,
    nodes: &[Node<S, E>],
    last: u32,
    finish: Option<E>,
    cost: f64,
    stats: SearchStats,
    keep_tree: bool,
) -> SearchOutcome<S, E> {
    let mut path = Vec::new();
    let mut cur = Some(last);
    while let Some(id) = cur {
        let n = &nodes[id as usize];
        path.push((n.state.clone(), n.edge.clone()));
        cur = n.parent;
    }
    path.reverse();
    SearchOutcome {
        status,
        path,
        finish,
        cost,
        stats,
        tree: tree_of(nodes, keep_tree),
    }
}

/// The search tree as a petgraph graph (node weight: state and g; edges parent -> child),
/// for inspection and DOT export (`petgraph::dot::Dot`).
pub fn tree_to_graph<S: Clone>(
    tree: &[(S, Option<usize>, f64)],
) -> petgraph::graph::DiGraph<(S, f64), ()> {
    let mut graph = petgraph::graph::DiGraph::with_capacity(tree.len(), tree.len());
    let ids: Vec<_> = tree
        .iter()
        .map(|(s, _, g)| graph.add_node((s.clone(), *g)))
        .collect();
    for (k, (_, parent, _)) in tree.iter().enumerate() {
        if let Some(p) = parent {
            graph.add_edge(ids[*p], ids[k], ());
        }
    }
    graph
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 4-connected grid with walls; unit costs; Manhattan heuristic.
    struct Grid {
        w: i32,
        h: i32,
        walls: Vec<(i32, i32)>,
        goal: (i32, i32),
        stop_after_polls: Option<usize>,
        polls: usize,
    }

    impl SearchProblem for Grid {
        type State = (i32, i32);
        type Edge = char;
        fn successors(&mut self, s: &(i32, i32), out: &mut Vec<((i32, i32), f64, char)>) {
            for (dx, dy, c) in [(1, 0, 'E'), (-1, 0, 'W'), (0, 1, 'N'), (0, -1, 'S')] {
                let n = (s.0 + dx, s.1 + dy);
                if n.0 >= 0 && n.1 >= 0 && n.0 < self.w && n.1 < self.h && !self.walls.contains(&n)
                {
                    out.push((n, 1.0, c));
                }
            }
        }
        fn heuristic(&mut self, s: &(i32, i32)) -> f64 {
            ((self.goal.0 - s.0).abs() + (self.goal.1 - s.1).abs()) as f64
        }
        fn is_goal(&mut self, s: &(i32, i32)) -> bool {
            *s == self.goal
        }
        fn should_stop(&mut self) -> bool {
            self.polls += 1;
            self.stop_after_polls.is_some_and(|n| self.polls > n)
        }
    }

    fn grid(walls: Vec<(i32, i32)>) -> Grid {
        Grid {
            w: 10,
            h: 10,
            walls,
            goal: (9, 0),
            stop_after_polls: None,
            polls: 0,
        }
    }

    #[test]
    fn finds_the_shortest_path_around_a_wall() {
        let walls: Vec<_> = (0..9).map(|y| (5, y)).collect();
        let mut g = grid(walls);
        let out = astar(&mut g, (0, 0), &SearchOptions::default());
        assert_eq!(out.status, SearchStatus::Found);
        // Up to y = 9, across, and down: 9 + 9 + 9 = 27.
        assert_eq!(out.cost, 27.0);
        assert_eq!(out.path.len(), 28);
        assert_eq!(out.path[0], ((0, 0), None));
        assert_eq!(out.path.last().unwrap().0, (9, 0));
    }

    #[test]
    fn same_input_same_path() {
        let a = astar(
            &mut grid(vec![(3, 0), (3, 1)]),
            (0, 0),
            &SearchOptions::default(),
        );
        let b = astar(
            &mut grid(vec![(3, 0), (3, 1)]),
            (0, 0),
            &SearchOptions::default(),
        );
        let pa: Vec<_> = a.path.iter().map(|p| p.1).collect();
        let pb: Vec<_> = b.path.iter().map(|p| p.1).collect();
        assert_eq!(pa, pb);
        assert_eq!(a.stats, b.stats);
    }

    #[test]
    fn unreachable_goal_exhausts() {
        let walls = (0..10).map(|y| (5, y)).collect();
        let out = astar(&mut grid(walls), (0, 0), &SearchOptions::default());
        assert_eq!(out.status, SearchStatus::Exhausted);
        assert_eq!(out.stats.expansions, 50);
        assert!(out.path.is_empty() && out.cost.is_infinite());
    }

    #[test]
    fn budgets_stop_the_search() {
        let walls: Vec<_> = (0..9).map(|y| (5, y)).collect();
        let opts = SearchOptions {
            max_expansions: 10,
            ..Default::default()
        };
        let out = astar(&mut grid(walls.clone()), (0, 0), &opts);
        assert_eq!(out.status, SearchStatus::ExpansionBudget);
        assert_eq!(out.stats.expansions, 10);
        let mut g = grid(walls);
        g.stop_after_polls = Some(1);
        let opts = SearchOptions {
            poll_every: 4,
            ..Default::default()
        };
        let out = astar(&mut g, (0, 0), &opts);
        assert_eq!(out.status, SearchStatus::Stopped);
        assert_eq!(out.stats.expansions, 4);
    }

    /// A finishing edge from (2, 0) that costs 100 is not taken while a cheaper path exists.
    struct Finishing(Grid, f64);
    impl SearchProblem for Finishing {
        type State = (i32, i32);
        type Edge = char;
        fn successors(&mut self, s: &(i32, i32), out: &mut Vec<((i32, i32), f64, char)>) {
            self.0.successors(s, out)
        }
        fn heuristic(&mut self, s: &(i32, i32)) -> f64 {
            self.0.heuristic(s)
        }
        fn is_goal(&mut self, s: &(i32, i32)) -> bool {
            self.0.is_goal(s)
        }
        fn finish(&mut self, s: &(i32, i32), _g: f64) -> Option<(f64, char)> {
            (*s == (2, 0)).then_some((self.1, '*'))
        }
    }

    #[test]
    fn finishing_edges_compete_on_cost() {
        let expensive = astar(
            &mut Finishing(grid(vec![]), 100.0),
            (0, 0),
            &SearchOptions::default(),
        );
        assert_eq!(expensive.cost, 9.0);
        assert!(expensive.finish.is_none());
        let keep = SearchOptions {
            keep_tree: true,
            ..Default::default()
        };
        let cheap = astar(&mut Finishing(grid(vec![]), 1.0), (0, 0), &keep);
        assert_eq!(cheap.cost, 3.0);
        assert_eq!(cheap.finish, Some('*'));
        assert_eq!(cheap.path.last().unwrap().0, (2, 0));
        let tree = tree_to_graph(&cheap.tree);
        assert_eq!(tree.node_count(), cheap.tree.len());
        assert_eq!(tree.edge_count(), cheap.tree.len() - 1);
        assert!(tree.node_count() > 1);
        // Without asking, the tree is not copied.
        let plain = astar(
            &mut Finishing(grid(vec![]), 1.0),
            (0, 0),
            &SearchOptions::default(),
        );
        assert!(plain.tree.is_empty());
        assert_eq!(plain.cost, cheap.cost);
    }
}
