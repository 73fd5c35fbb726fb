"""bogie_cli.benchmarks"""
