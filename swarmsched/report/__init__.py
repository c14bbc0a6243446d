"""swarmsched.report"""
