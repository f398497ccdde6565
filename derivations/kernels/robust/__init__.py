"""robust's tiers: the programs (an error bound per lane), their printer, error-free transformations, rescaling and
the exact discriminant."""
