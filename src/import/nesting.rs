//! Nesting in drawings (issue 21 §4): one walk over the graph a drawing's references make —
//! SVG elements with their children, `<use>` and `url(#…)` targets; DXF blocks with the blocks
//! their INSERTs name — shared by both readers. It visits every node reachable from a root
//! once, children first, with an explicit stack (a drawing nested 10⁵ deep must not overflow
//! the caller's stack: the readers' own recursions are what the walk guards), computes a value
//! per node from its children's values (memoised: a node used many times is computed once),
//! and finds cycles (a block that inserts itself, an element that uses itself), naming the
//! nodes on the cycle. The limits themselves are the readers' (`svg::MAX_NESTING`,
//! `dxf::MAX_BLOCK_DEPTH`).

use super::ImportError;
use std::collections::HashMap;
use std::hash::Hash;

/// Why a [`walk`] stopped.
#[derive(Debug)]
pub(crate) enum Walk<N> {
    /// A cycle: each node refers to the next, the last one to the first.
    Cycle(Vec<N>),
    /// The value of a node was refused (a limit the value function checks).
    Refused(ImportError),
}

/// The value of `root`: `value(n, deps)` is computed for every node `n` reachable from it
/// through `edges` (each edge carries a label `E`, handed back with the target's value), after
/// the values of all of `n`'s targets, and once per node. A cycle stops the walk
/// ([`Walk::Cycle`]), as does a value refused ([`Walk::Refused`]). Iterative: the depth of the
/// graph costs heap, not stack.
pub(crate) fn walk<N, E, V>(
    root: N,
    mut edges: impl FnMut(N) -> Vec<(N, E)>,
    mut value: impl FnMut(N, &[(E, &V)]) -> Result<V, ImportError>,
) -> Result<V, Walk<N>>
where
    N: Copy + Eq + Hash,
    E: Copy,
{
    struct Frame<N, E> {
        node: N,
        edges: Vec<(N, E)>,
        next: usize,
    }
    let mut done: HashMap<N, V> = HashMap::new();
    // The nodes on the current path, with their place on the stack.
    let mut on_path: HashMap<N, usize> = HashMap::from([(root, 0)]);
    let mut stack = vec![Frame {
        node: root,
        edges: edges(root),
        next: 0,
    }];
    while let Some(top) = stack.last_mut() {
        if let Some(&(m, _)) = top.edges.get(top.next) {
            top.next += 1;
            if done.contains_key(&m) {
                continue;
            }
            if let Some(&i) = on_path.get(&m) {
                return Err(Walk::Cycle(stack[i..].iter().map(|f| f.node).collect()));
            }
            on_path.insert(m, stack.len());
            let e = edges(m);
            stack.push(Frame {
                node: m,
                edges: e,
                next: 0,
            });
            continue;
        }
        let f = stack.pop().expect("the loop's top");
        on_path.remove(&f.node);
        let v = {
            let deps: Vec<(E, &V)> = f
                .edges
                .iter()
                .map(|(m, e)| (*e, done.get(m).expect("every target is done first")))
                .collect();
            value(f.node, &deps).map_err(Walk::Refused)?
        };
        if stack.is_empty() {
            return Ok(v);
        }
        done.insert(f.node, v);
    }
    unreachable!("the root is the last node done")
}

/// At most this many names of a cycle in a message (the first ones, then `…`, then the first
/// again).
const SHOWN: usize = 8;

/// `a → b → c → a`: a cycle's names for a message, at most [`SHOWN`] of them.
pub(crate) fn cycle_names(names: &[String]) -> Vec<String> {
    let mut v: Vec<String> = names.iter().take(SHOWN).cloned().collect();
    if names.len() > SHOWN {
        v.push(format!("… ({} more)", names.len() - SHOWN));
    }
    if let Some(first) = names.first() {
        v.push(first.clone());
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The longest path in edges from each node of a small graph, and the cycle named.
    #[test]
    fn values_come_children_first_once_each_and_cycles_are_named() {
        // 0 → 1 → 3, 0 → 2 → 3, 3 → 4: 3 and 4 are computed once.
        let g: Vec<Vec<usize>> = vec![vec![1, 2], vec![3], vec![3], vec![4], vec![]];
        let mut calls = 0;
        let depth = walk(
            0usize,
            |n| g[n].iter().map(|&m| (m, ())).collect(),
            |_, deps: &[((), &usize)]| {
                calls += 1;
                Ok(deps.iter().map(|(_, d)| **d + 1).max().unwrap_or(0))
            },
        )
        .unwrap();
        assert_eq!((depth, calls), (3, 5));
        // 0 → 1 → 2 → 1: the cycle is 1, 2.
        let g: Vec<Vec<usize>> = vec![vec![1], vec![2], vec![1]];
        let e = walk(
            0usize,
            |n| g[n].iter().map(|&m| (m, ())).collect(),
            |_, _: &[((), &())]| Ok(()),
        )
        .unwrap_err();
        assert!(matches!(&e, Walk::Cycle(c) if c == &[1, 2]), "{e:?}");
        // A node that refers to itself.
        let e = walk(7usize, |n| vec![(n, ())], |_, _: &[((), &())]| Ok(())).unwrap_err();
        assert!(matches!(&e, Walk::Cycle(c) if c == &[7]), "{e:?}");
        // A chain of 10⁶ nodes: no recursion, so no stack to overflow.
        let n = 1_000_000usize;
        let depth = walk(
            0usize,
            |k| if k < n { vec![(k + 1, ())] } else { vec![] },
            |_, deps: &[((), &usize)]| Ok(deps.first().map_or(0, |(_, d)| **d + 1)),
        )
        .unwrap();
        assert_eq!(depth, n);
        let names: Vec<String> = (0..20).map(|k| format!("b{k}")).collect();
        assert_eq!(
            cycle_names(&names).join(" → "),
            "b0 → b1 → b2 → b3 → b4 → b5 → b6 → b7 → … (12 more) → b0"
        );
        assert_eq!(cycle_names(&names[..1]).join(" → "), "b0 → b0");
    }
}
