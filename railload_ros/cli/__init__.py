"""The railload command line tool."""
