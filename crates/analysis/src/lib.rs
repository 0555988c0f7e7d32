//! Analysis of saved piles (see ARCHITECTURE.md).
