"""Forward model of a manipulation task that synthesizes sensor bags."""
