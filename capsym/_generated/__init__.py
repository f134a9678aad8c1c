"""Numeric code generated from the derivations by `capsym codegen`."""
