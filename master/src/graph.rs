//! Ordering components from the connection graph.
//!
//! Gauss-Seidel co-simulation of a one-way coupled system steps each component after all of
//! its upstream components, so that the inputs it receives for `t -> t + h` are already the
//! upstream outputs at `t + h` (no one-step lag along a chain; Kübler & Schiehlen,
//! "Two methods of simulator coupling", Math. Comput. Model. Dyn. Syst. 6, 2000, section 3).
//! The order is a topological order of the directed graph "upstream -> downstream". A cycle
//! (a strongly connected component with more than one member, or a self-loop) has no such
//! order: it is reported, or stepped Jacobi-style inside the group on request.
//!
//! Strongly connected components are found with Tarjan's algorithm (Tarjan, "Depth-first
//! search and linear graph algorithms", SIAM J. Comput. 1, 1972), which emits them in
//! reverse topological order; reversing gives the stepping order.

/// Groups of component indices in stepping order: each group is a strongly connected
/// component; a group of one without a self-loop is an ordinary Gauss-Seidel step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schedule {
    /// The groups, upstream first; members of a group in ascending index order.
    pub groups: Vec<Vec<usize>>,
    /// Whether each group is a cycle (more than one member, or a self-loop).
    pub cyclic: Vec<bool>,
}

impl Schedule {
    /// The groups that are cycles (`cyclic`), in stepping order: the master steps them
    /// Jacobi-style when asked to and refuses them otherwise.
    pub fn cycles(&self) -> impl Iterator<Item = &Vec<usize>> {
        self.groups
            .iter()
            .zip(&self.cyclic)
            .filter(|(_, c)| **c)
            .map(|(g, _)| g)
    }

    /// The components in stepping order.
    pub fn order(&self) -> Vec<usize> {
        self.groups.iter().flatten().copied().collect()
    }
}

/// Orders `n` nodes joined by directed `edges` (from, to). Ties between independent nodes
/// keep ascending index order (the order of the system file), so a schedule is reproducible.
pub fn schedule(n: usize, edges: &[(usize, usize)]) -> Schedule {
    let mut adj = vec![Vec::new(); n];
    let mut self_loop = vec![false; n];
    for &(a, b) in edges {
        if a < n && b < n {
            adj[a].push(b);
            if a == b {
                self_loop[a] = true;
            }
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    // Iterative Tarjan.
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut sccs: Vec<Vec<usize>> = Vec::new();
    let mut next = 0;
    // Visit roots in descending order so that, after reversal, independent nodes come out in
    // ascending order.
    for root in (0..n).rev() {
        if index[root] != usize::MAX {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut i)) = call.last_mut() {
            if *i < adj[v].len() {
                let w = adj[v][*i];
                *i += 1;
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                call.pop();
                if let Some(&(u, _)) = call.last() {
                    low[u] = low[u].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut scc = Vec::new();
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        scc.push(w);
                        if w == v {
                            break;
                        }
                    }
                    scc.sort_unstable();
                    sccs.push(scc);
                }
            }
        }
    }
    sccs.reverse();
    let cyclic = sccs
        .iter()
        .map(|g| g.len() > 1 || self_loop[g[0]])
        .collect();
    Schedule {
        groups: sccs,
        cyclic,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_written_backwards_is_stepped_upstream_first() {
        // 2 -> 0 -> 1
        let s = schedule(3, &[(2, 0), (0, 1)]);
        assert_eq!(s.order(), vec![2, 0, 1]);
        assert!(s.cycles().next().is_none());
    }

    #[test]
    fn independent_components_keep_file_order() {
        let s = schedule(4, &[]);
        assert_eq!(s.order(), vec![0, 1, 2, 3]);
    }

    #[test]
    fn every_edge_goes_forward_in_a_diamond() {
        let edges = [(3, 1), (3, 2), (1, 0), (2, 0), (4, 3)];
        let s = schedule(5, &edges);
        let pos: Vec<usize> = (0..5)
            .map(|k| s.order().iter().position(|&x| x == k).unwrap())
            .collect();
        for (a, b) in edges {
            assert!(pos[a] < pos[b], "{a} -> {b} in {:?}", s.order());
        }
    }

    #[test]
    fn cycles_are_found_with_their_members() {
        // 0 -> 1 -> 2 -> 1, 2 -> 3, 4 -> 4
        let s = schedule(5, &[(0, 1), (1, 2), (2, 1), (2, 3), (4, 4)]);
        let cycles: Vec<_> = s.cycles().cloned().collect();
        assert!(
            cycles.contains(&vec![1, 2]) && cycles.contains(&vec![4]),
            "{cycles:?}"
        );
        let o = s.order();
        let p = |k| o.iter().position(|&x| x == k).unwrap();
        assert!(p(0) < p(1) && p(2) < p(3));
    }
}
