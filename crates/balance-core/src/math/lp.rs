//! A small dense linear program (fixed capacity, allocation-free), used to
//! decide redundancy of rows in the MOA-set construction of section 5.7.
