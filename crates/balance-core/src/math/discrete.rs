//! Discretization of continuous LTI pairs `(A, B)`: forward Euler as in
//! section 5.7 (`A_k = dt A + E`, `B_k = dt B`) and exact zero-order hold.
