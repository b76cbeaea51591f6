//! Why the planner's hot loop uses its own A* rather than petgraph's: the same 8-connected
//! 300 x 300 grid with 25 % random obstacles (seeded) searched by `kinoplan::search::astar` over
//! the implicit graph, and by `petgraph::algo::astar` over an explicit graph (timed with and
//! without building the graph). Both costs are asserted equal before timing.
//!
//! The lattice the planner searches is implicit and mostly never visited (cells x 72 headings
//! x gears), so an explicit graph would have to be built first; the planner also needs budgets,
//! cancellation, finishing edges (analytic expansion) and state replacement (hybrid A*), which
//! petgraph's astar does not offer. petgraph is used where the graph is explicit: the search
//! tree export (`search::tree_to_graph`).
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use petgraph::graph::{NodeIndex, UnGraph};
use std::hint::black_box;

use kinoplan::search::{SearchOptions, SearchProblem, SearchStatus, astar};

const N: i32 = 300;

fn blocked_cells(seed: u64) -> Vec<bool> {
    let mut x = seed;
    let mut v: Vec<bool> = (0..N * N)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x.is_multiple_of(4)
        })
        .collect();
    v[0] = false;
    v[(N * N - 1) as usize] = false;
    v
}

const MOVES: [(i32, i32, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

fn octile(x: i32, y: i32) -> f64 {
    let (dx, dy) = (((N - 1) - x).abs() as f64, ((N - 1) - y).abs() as f64);
    dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
}

struct Grid<'a>(&'a [bool]);

impl SearchProblem for Grid<'_> {
    type State = (i32, i32);
    type Edge = ();
    fn successors(&mut self, s: &(i32, i32), out: &mut Vec<((i32, i32), f64, ())>) {
        for (dx, dy, c) in MOVES {
            let (x, y) = (s.0 + dx, s.1 + dy);
            if x >= 0 && y >= 0 && x < N && y < N && !self.0[(y * N + x) as usize] {
                out.push(((x, y), c, ()));
            }
        }
    }
    fn heuristic(&mut self, s: &(i32, i32)) -> f64 {
        octile(s.0, s.1)
    }
    fn is_goal(&mut self, s: &(i32, i32)) -> bool {
        *s == (N - 1, N - 1)
    }
}

fn build_graph(blocked: &[bool]) -> UnGraph<(), f64> {
    let mut g = UnGraph::with_capacity((N * N) as usize, (4 * N * N) as usize);
    for _ in 0..N * N {
        g.add_node(());
    }
    for y in 0..N {
        for x in 0..N {
            if blocked[(y * N + x) as usize] {
                continue;
            }
            for (dx, dy, c) in &MOVES[..] {
                let (nx, ny) = (x + dx, y + dy);
                // Each undirected edge once: only "forward" half of the moves.
                if (*dy, *dx) < (0, 0) || (*dy == 0 && *dx < 0) {
                    continue;
                }
                if nx >= 0 && ny >= 0 && nx < N && ny < N && !blocked[(ny * N + nx) as usize] {
                    g.add_edge(
                        NodeIndex::new((y * N + x) as usize),
                        NodeIndex::new((ny * N + nx) as usize),
                        *c,
                    );
                }
            }
        }
    }
    g
}

fn petgraph_cost(g: &UnGraph<(), f64>) -> Option<f64> {
    let goal = NodeIndex::new((N * N - 1) as usize);
    petgraph::algo::astar(
        g,
        NodeIndex::new(0),
        |n| n == goal,
        |e| *e.weight(),
        |n| {
            let i = n.index() as i32;
            octile(i % N, i / N)
        },
    )
    .map(|(c, _)| c)
}

fn bench(c: &mut Criterion) {
    let blocked = blocked_cells(0x9e37_79b9_7f4a_7c15);
    let ours = astar(&mut Grid(&blocked), (0, 0), &SearchOptions::default());
    assert_eq!(ours.status, SearchStatus::Found);
    let graph = build_graph(&blocked);
    let theirs = petgraph_cost(&graph).expect("petgraph finds the path");
    assert!(
        (ours.cost - theirs).abs() < 1e-9,
        "{} vs {theirs}",
        ours.cost
    );

    c.bench_function("kinoplan_astar_implicit_300x300", |b| {
        b.iter(|| {
            astar(
                &mut Grid(black_box(&blocked)),
                (0, 0),
                &SearchOptions::default(),
            )
            .cost
        })
    });
    c.bench_function("petgraph_astar_prebuilt_300x300", |b| {
        b.iter(|| petgraph_cost(black_box(&graph)))
    });
    c.bench_function("petgraph_astar_with_build_300x300", |b| {
        b.iter(|| petgraph_cost(&build_graph(black_box(&blocked))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
